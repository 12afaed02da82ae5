#include "compiler/edits/edit_kind.h"

namespace r3dm {

const std::vector<std::string> kHeightRules = {"min", "max", "mean", "median", "plane"};
const std::vector<std::string> kModes = {"both", "cut", "fill"};
const std::vector<std::string> kPropagations = {"direct", "raycast", "nearest", "linear"};

std::vector<KeyDecl> common_edit_keys() {
  return {
      {"id", KeyType::kString, true, "unique name of the edit, used in plans, logs and node names"},
      {"kind", KeyType::kChoice, true, "what the edit does", {"flatten", "offset", "model", "patch"}},
      {"enabled", KeyType::kBool, false, "false keeps the edit in the manifest but skips it"},
      {"order", KeyType::kInteger, false, "application order; edits without it have 0; ties keep file order"},
      {"note", KeyType::kString, false, "free text for reviewers"},
  };
}

const std::vector<const EditKind*>& edit_kinds() {
  static const std::vector<const EditKind*> kinds = {&flatten_kind(), &offset_kind(), &model_kind(), &patch_kind()};
  return kinds;
}

const EditKind* find_edit_kind(std::string_view name) {
  for (const EditKind* k : edit_kinds())
    if (k->name == name) return k;
  return nullptr;
}

}  // namespace r3dm

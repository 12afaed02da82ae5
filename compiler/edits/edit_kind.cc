#include "compiler/edits/edit_kind.h"

namespace r3dm {

namespace {

// The kinds' names straight from EditBody's types: no list to keep in step, and no static
// initialisation order between the kinds' declarations (which call common_edit_keys()).
template <class... Kind>
std::vector<std::string> kind_names(const std::variant<Kind...>*) {
  return {Kind::kKind...};
}

template <class... Kind>
std::vector<const EditKind*> kinds(const std::variant<Kind...>*) {
  return {&Kind::decl()...};
}

}  // namespace

std::vector<KeyDecl> common_edit_keys() {
  return {
      {.name = "id",
       .type = KeyType::kString,
       .required = true,
       .doc = "unique name of the edit, used in plans, logs and node names"},
      {.name = "kind",
       .type = KeyType::kChoice,
       .required = true,
       .doc = "what the edit does",
       .choices = kind_names(static_cast<const EditBody*>(nullptr))},
      {.name = "enabled",
       .type = KeyType::kBool,
       .doc = "false keeps the edit in the manifest but skips it",
       .def = true},
      {.name = "order",
       .type = KeyType::kInteger,
       .doc = "application order; edits without it have 0; ties keep file order",
       .def = 0.0},
      {.name = "note", .type = KeyType::kString, .doc = "free text for reviewers"},
  };
}

KeyDecl blend_key() {
  return {.name = "blend",
          .type = KeyType::kLength,
          .doc = "width of the smooth transition band outside the footprint (default 0)",
          .min = 0.0,
          .max = kMaxBand,
          .def = 0.0};
}

KeyDecl propagate_key() {
  return {.name = "propagate",
          .type = KeyType::kChoice,
          .doc = "how coarser levels follow: direct (default), raycast, nearest, linear",
          .choices = words<Propagation>(),
          .def = word(Propagation::kDirect)};
}

const std::vector<const EditKind*>& edit_kinds() {
  static const std::vector<const EditKind*> all = kinds(static_cast<const EditBody*>(nullptr));
  return all;
}

const EditKind* find_edit_kind(std::string_view name) {
  for (const EditKind* k : edit_kinds())
    if (k->name == name) return k;
  return nullptr;
}

}  // namespace r3dm

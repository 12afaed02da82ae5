#include "compiler/syntax.h"

namespace r3dm {

const SNode* SNode::get(std::string_view key) const {
  for (const auto& [k, v] : members)
    if (k == key) return &v;
  return nullptr;
}

const char* SNode::type_name() const {
  switch (type) {
    case Type::kTable: return "a table";
    case Type::kArray: return "an array";
    case Type::kString: return "a string";
    case Type::kInteger: return "an integer";
    case Type::kFloat: return "a number";
    case Type::kBool: return "a boolean";
  }
  return "a value";
}

}  // namespace r3dm

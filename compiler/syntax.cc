#include "compiler/syntax.h"

namespace r3dm {

const SNode* SNode::get(std::string_view name) const {
  for (const SNode& v : members)
    if (v.key == name) return &v;
  return nullptr;
}

const char* SNode::type_name() const {
  switch (type) {
    case Type::kTable:
      return "a table";
    case Type::kArray:
      return "an array";
    case Type::kString:
      return "a string";
    case Type::kInteger:
      return "an integer";
    case Type::kFloat:
      return "a number";
    case Type::kBool:
      return "a boolean";
    case Type::kDateTime:
      return "a date-time";
  }
  return "a value";
}

}  // namespace r3dm

#include "compiler/keys.h"

namespace r3dm {

const KeyDecl* TableDecl::find(std::string_view key) const {
  for (const KeyDecl& k : keys)
    if (k.name == key) return &k;
  return nullptr;
}

std::vector<std::string> TableDecl::names() const {
  std::vector<std::string> n;
  for (const KeyDecl& k : keys) n.push_back(k.name);
  return n;
}

}  // namespace r3dm

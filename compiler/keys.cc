#include "compiler/keys.h"

#include <cstdio>
#include <cstdlib>

namespace r3dm {

const KeyDecl* TableDecl::find(std::string_view key) const {
  for (const KeyDecl& k : keys)
    if (k.name == key) return &k;
  return nullptr;
}

const KeyDecl& TableDecl::key(std::string_view key) const {
  if (const KeyDecl* k = find(key)) return *k;
  std::fprintf(stderr, "r3dm-edit: internal error: table '%s' declares no key '%.*s'\n",
               name.c_str(), int(key.size()), key.data());
  std::abort();
}

std::vector<std::string> TableDecl::names() const {
  std::vector<std::string> n;
  for (const KeyDecl& k : keys) n.push_back(k.name);
  return n;
}

}  // namespace r3dm

#pragma once
// The syntax tree both manifest syntaxes are read into: tables, arrays and scalars, each with
// its source position. Validation, fmt and the schema tests work on this one form.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "compiler/diagnostics.h"

namespace r3dm {

struct SNode {
  // kDateTime: a TOML date or time (str holds its text); no manifest key takes one.
  enum class Type { kTable, kArray, kString, kInteger, kFloat, kBool, kDateTime };
  Type type = Type::kTable;
  Loc loc;      // where the value starts
  Loc key_loc;  // where the key naming it starts (members of tables); else == loc
  std::string str;
  int64_t integer = 0;
  double number = 0;  // kFloat, and kInteger converted
  bool boolean = false;
  std::string key;             // the member name, for members of a table
  std::vector<SNode> members;  // kTable, in source order
  std::vector<SNode> items;    // kArray

  bool is_number() const { return type == Type::kFloat || type == Type::kInteger; }
  bool is_table() const { return type == Type::kTable; }
  bool is_array() const { return type == Type::kArray; }
  bool is_string() const { return type == Type::kString; }
  const SNode* get(std::string_view name) const;
  // "a string", "an integer", ... for messages.
  const char* type_name() const;
};

struct SyntaxTree {
  std::shared_ptr<const SourceFile> source;
  std::string syntax;         // "toml" or "xml"
  SNode root;                 // a table
  std::vector<Loc> comments;  // where comments are (fmt would drop them)
};

}  // namespace r3dm

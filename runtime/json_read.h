#pragma once
// A small JSON reader for r3dm-edit's own files (the lock file of a previous build): strict
// RFC 8259 values into a tree, numbers kept as their text. Built for files a user may have
// edited or broken: bounded depth, no recursion past it, a clear error with the byte offset.
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  std::string text;                          // a string's value, or a number's text
  std::vector<JsonValue> items;              // array
  std::map<std::string, JsonValue> members;  // object (a repeated key keeps the last value)

  // Lookups that never fail: a missing member or a wrong type gives an empty value.
  const JsonValue& operator[](const std::string& key) const;
  const std::string& str() const { return text; }
  bool is_object() const { return type == Type::kObject; }
};

// Parses a whole document. Errors: "offset N: <what>".
Result<JsonValue> parse_json(std::string_view text);

}  // namespace r3dm

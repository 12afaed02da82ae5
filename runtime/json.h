#pragma once
// A small JSON writer with one fixed formatting (sorted by the caller, 2-space indent), so
// that machine-readable outputs are byte-stable and diff well.
#include <string>
#include <string_view>
#include <vector>

namespace r3dm {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(const std::string& s);
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& value(double v, int decimals = 6);
  JsonWriter& value(long long v);
  JsonWriter& value(int v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(size_t v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(bool b);
  JsonWriter& null();
  const std::string& str() const { return out_; }

  // A double-quoted string with JSON escapes; with escape_del also U+007F (TOML forbids it raw).
  static std::string quote(const std::string& s, bool escape_del = false);
  // The same, appended to `o` (no temporary: the lock file holds thousands of strings).
  static void append_quoted(std::string& o, std::string_view s, bool escape_del);

 private:
  void before_value();
  void newline();
  std::string out_;
  std::vector<int> counts_;  // items written per open container
  bool after_key_ = false;
};

}  // namespace r3dm

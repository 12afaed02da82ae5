#include "runtime/json.h"

#include <cmath>
#include <cstdio>

#include "runtime/dataset.h"

namespace r3dm {

void JsonWriter::append_quoted(std::string& o, std::string_view s, bool escape_del) {
  o += '"';
  size_t plain = 0;  // start of the run of characters copied as they are
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const char* esc = c == '"'    ? "\\\""
                      : c == '\\' ? "\\\\"
                      : c == '\n' ? "\\n"
                      : c == '\r' ? "\\r"
                      : c == '\t' ? "\\t"
                                  : nullptr;
    if (!esc && c >= 0x20 && !(escape_del && c == 0x7f)) continue;
    o.append(s.data() + plain, i - plain);
    plain = i + 1;
    if (esc) {
      o += esc;
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    }
  }
  o.append(s.data() + plain, s.size() - plain);
  o += '"';
}

std::string JsonWriter::quote(const std::string& s, bool escape_del) {
  std::string o;
  o.reserve(s.size() + 2);
  append_quoted(o, s, escape_del);
  return o;
}

void JsonWriter::newline() {
  out_ += '\n';
  out_.append(counts_.size() * 2, ' ');
}

void JsonWriter::before_value() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!counts_.empty()) {
    if (counts_.back()++ > 0) out_ += ',';
    newline();
  }
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  counts_.push_back(0);
  return *this;
}
JsonWriter& JsonWriter::end_object() {
  const int n = counts_.back();
  counts_.pop_back();
  if (n) newline();
  out_ += '}';
  if (counts_.empty()) out_ += '\n';
  return *this;
}
JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  counts_.push_back(0);
  return *this;
}
JsonWriter& JsonWriter::end_array() {
  const int n = counts_.back();
  counts_.pop_back();
  if (n) newline();
  out_ += ']';
  if (counts_.empty()) out_ += '\n';
  return *this;
}
JsonWriter& JsonWriter::key(const std::string& k) {
  before_value();
  append_quoted(out_, k, false);
  out_ += ": ";
  after_key_ = true;
  return *this;
}
JsonWriter& JsonWriter::value(const std::string& s) {
  before_value();
  append_quoted(out_, s, false);
  return *this;
}
JsonWriter& JsonWriter::value(double v, int decimals) {
  before_value();
  if (std::isfinite(v))
    append_fixed(out_, v, decimals);
  else
    out_ += "null";
  return *this;
}
JsonWriter& JsonWriter::value(long long v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}
JsonWriter& JsonWriter::value(bool b) {
  before_value();
  out_ += b ? "true" : "false";
  return *this;
}
JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  return *this;
}

}  // namespace r3dm

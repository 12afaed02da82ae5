#include "runtime/json.h"

#include <gtest/gtest.h>

#include <random>

#include "runtime/json_read.h"

namespace r3dm {
namespace {

TEST(Json, QuoteEscapesWhatJsonRequires) {
  EXPECT_EQ(JsonWriter::quote("plain"), "\"plain\"");
  EXPECT_EQ(JsonWriter::quote("a\"b\\c\nd\re\tf"), "\"a\\\"b\\\\c\\nd\\re\\tf\"");
  EXPECT_EQ(JsonWriter::quote(std::string("x\x01y\x1f", 4)), "\"x\\u0001y\\u001f\"");
  EXPECT_EQ(JsonWriter::quote("\x7f"), "\"\x7f\"");
  EXPECT_EQ(JsonWriter::quote("\x7f", true), "\"\\u007f\"");
  EXPECT_EQ(JsonWriter::quote("\xc3\xa5"), "\"\xc3\xa5\"") << "UTF-8 passes as it is";
}

// Whatever a writer quotes, the reader gives back byte for byte (the lock file stores every
// edit's text as a string and explain compares what it reads back).
TEST(Json, StringsRoundTripThroughWriterAndReader) {
  std::mt19937 rng(5);
  const std::string alphabet =
      std::string("ab \"\\/\n\r\t\b\f{}[],:") + std::string(1, '\0') + "\x01\x1f\x7f";
  for (int k = 0; k < 3000; ++k) {
    std::string s;
    const size_t n = rng() % 40;
    for (size_t i = 0; i < n; ++i)
      s += rng() % 4 ? alphabet[rng() % alphabet.size()] : char('a' + rng() % 26);
    JsonWriter j;
    j.begin_object().key(s).value(s).end_object();
    auto v = parse_json(j.str());
    ASSERT_TRUE(v.ok()) << j.str();
    ASSERT_EQ(v->members.size(), 1u);
    EXPECT_EQ(v->members.begin()->first, s);
    EXPECT_EQ(v->members.begin()->second.str(), s);
  }
}

TEST(Json, ReaderRefusesBrokenStrings) {
  EXPECT_FALSE(parse_json("\"abc").ok());
  EXPECT_FALSE(parse_json("\"ab\\").ok());
  EXPECT_FALSE(parse_json(std::string("\"a\x01\"", 4)).ok());
  EXPECT_FALSE(parse_json("\"\\x\"").ok());
  auto v = parse_json("\"a\\u00e5\\ud83d\\ude00b\"");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->str(),
            "a\xc3\xa5\xf0\x9f\x98\x80"
            "b");
}

}  // namespace
}  // namespace r3dm

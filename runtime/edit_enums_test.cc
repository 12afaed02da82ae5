#include "runtime/edit_enums.h"

#include <gtest/gtest.h>

namespace r3dm {
namespace {

template <class E>
void round_trips() {
  for (const std::string& w : words<E>()) {
    const auto v = parse_word<E>(w);
    ASSERT_TRUE(v.has_value()) << w;
    EXPECT_EQ(word(*v), w);
  }
  EXPECT_FALSE(parse_word<E>("").has_value());
  EXPECT_FALSE(parse_word<E>("no-such-word").has_value());
}

TEST(EditEnums, EveryWordRoundTrips) {
  round_trips<HeightRule>();
  round_trips<FlattenMode>();
  round_trips<Propagation>();
  round_trips<UpAxis>();
  round_trips<Anchor>();
}

TEST(EditEnums, WordsFromAValueSkipTheOnesBefore) {
  EXPECT_EQ(words(HeightRule::kMin),
            (std::vector<std::string>{"min", "max", "mean", "median", "plane"}));
  EXPECT_EQ(words(Propagation::kRaycast),
            (std::vector<std::string>{"raycast", "nearest", "linear"}));
  EXPECT_EQ(word(Anchor::kBaseCenter), "base-center");
}

}  // namespace
}  // namespace r3dm

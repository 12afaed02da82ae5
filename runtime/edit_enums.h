#pragma once
// The closed sets of choices edits are made of (height rule, mode, propagation, up axis,
// anchor): parsed once from the manifest's words, carried as enums through the compiler, the
// plan and the runtime, and turned back into the same words only for plans, messages and docs.
// Each enum's words are listed once, here (kNames); key declarations take their choices from it.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace r3dm {

// How a flatten's target height is found: a given value, a statistic of the finest terrain
// inside the footprint, or the least-squares plane through its boundary.
enum class HeightRule { kValue, kMin, kMax, kMean, kMedian, kPlane };
// Which way a flatten may move the ground: both ways, only down (cut) or only up (fill).
enum class FlattenMode { kBoth, kCut, kFill };
// How coarser levels follow an edit: evaluated directly on them, or by the change of the finest
// surface (runtime/kernels/propagate.h).
enum class Propagation { kDirect, kRaycast, kNearest, kLinear };
// A model file's up axis (glTF and many OBJ exporters are y-up).
enum class UpAxis { kZ, kY };
// The model point placed at `position`: its own origin, or the centre of its base.
enum class Anchor { kOrigin, kBaseCenter };

template <class E>
struct EnumWords;  // kNames: the manifest word of each value, in enum order

template <>
struct EnumWords<HeightRule> {
  static constexpr std::array<std::string_view, 6> kNames = {"value", "min",    "max",
                                                             "mean",  "median", "plane"};
};
template <>
struct EnumWords<FlattenMode> {
  static constexpr std::array<std::string_view, 3> kNames = {"both", "cut", "fill"};
};
template <>
struct EnumWords<Propagation> {
  static constexpr std::array<std::string_view, 4> kNames = {"direct", "raycast", "nearest",
                                                             "linear"};
};
template <>
struct EnumWords<UpAxis> {
  static constexpr std::array<std::string_view, 2> kNames = {"z", "y"};
};
template <>
struct EnumWords<Anchor> {
  static constexpr std::array<std::string_view, 2> kNames = {"origin", "base-center"};
};

// The word of a value ("cut" for FlattenMode::kCut).
template <class E>
std::string word(E v) {
  return std::string(EnumWords<E>::kNames[size_t(v)]);
}

// The value of a word, nullopt for any other.
template <class E>
std::optional<E> parse_word(std::string_view w) {
  const auto& names = EnumWords<E>::kNames;
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == w) return E(i);
  return std::nullopt;
}

// The words from `first` on, for key declarations' choices (HeightRule::kMin: the rules a
// manifest may name; a value is a number instead).
template <class E>
std::vector<std::string> words(E first = E(0)) {
  std::vector<std::string> out;
  for (size_t i = size_t(first); i < EnumWords<E>::kNames.size(); ++i)
    out.emplace_back(EnumWords<E>::kNames[i]);
  return out;
}

}  // namespace r3dm

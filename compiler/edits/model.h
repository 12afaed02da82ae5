#pragma once
// model: insert a 3-D model at a georeferenced position (docs/edits/model.md).
#include <array>
#include <optional>
#include <string>

#include "compiler/edits/kind_api.h"

namespace r3dm {

struct TableDecl;

struct ClearFootprint {
  bool height_given = false;  // else: the model's base (explicit z) or "min" (z from terrain)
  HeightRule rule = HeightRule::kMin;
  double height = 0;
  FlattenMode mode = FlattenMode::kBoth;
  double blend = 0;
  double margin = 0;  // metres around the model's footprint
};

struct ModelEdit {
  static constexpr const char* kKind = "model";
  static const EditKind& decl();
  std::string source;       // absolute path
  std::string source_text;  // as written
  std::array<double, 3> position{0, 0, 0};
  bool z_terrain = false;
  double z_offset = 0;
  double heading = 0, pitch = 0, roll = 0;  // degrees
  std::array<double, 3> scale{1, 1, 1};
  UpAxis up_axis = UpAxis::kZ;
  Anchor anchor = Anchor::kOrigin;
  std::optional<ClearFootprint> clear;
  int min_level = -1;           // -1: automatic
  double simplify_ratio = 0.5;  // triangle ratio per coarser level
  double simplify_error = 0;    // 0: from each level's resolution
};

// The keys of a model's clear_footprint and simplify tables.
const TableDecl& clear_footprint_decl();
const TableDecl& simplify_decl();

}  // namespace r3dm

R3DM_DECLARE_EDIT_KIND(ModelEdit)

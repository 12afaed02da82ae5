#pragma once
// model: insert a 3-D model at a georeferenced position (docs/edits/model.md).
#include "compiler/edits/edit_kind.h"

namespace r3dm {
// The keys of a model's clear_footprint and simplify tables.
const TableDecl& clear_footprint_decl();
const TableDecl& simplify_decl();
}  // namespace r3dm

#pragma once
// What every edit kind's runtime unit (runtime/ops/<kind>.h) provides, as overloads on its op
// type, declared for it by R3DM_DECLARE_EDIT_OPS. Callers reach them only through std::visit on
// PlanEdit::op (plan.cc, compiler/plan_text.cc, compiler/resolver.cc, lock_file.cc and the
// executor in runtime/exec/): a kind missing from a visit does not compile, and one that lacks a
// definition does not link.
//
//   // Plan JSON (docs/plan-format.md): the kind's keys, between "source" and "bbox". With
//   // for_hash, content only: input files by the SHA-256 of their bytes, not their path.
//   void write_json(JsonWriter& j, const PlanEdit& e, const XOp& op, bool for_hash);
//   // The kind's lines of `r3dm-edit plan` (what a reviewer checks).
//   void write_text(std::ostream& o, const PlanEdit& e, const XOp& op, const DatasetInfo& info);
//   // The input file the edit reads (model, patch), "" for none.
//   std::string input_file(const XOp& op);
//   // How far the edit reaches beyond its polygons (a blend band), in metres.
//   double reach(const XOp& op);
//   // The height the edit sets the ground to at (x, y), if it sets one (conflict warnings).
//   std::optional<double> target_height(const XOp& op, double x, double y);
//   // The ground point an inserted object stands on, if any (warnings about later edits).
//   std::optional<std::array<double, 2>> stands_at(const XOp& op);
//   // Coarser levels follow the change of the finest level (propagation, patches): the build
//   // must compute every finest tile the edit touches before them, and gives the edit a
//   // DeltaField (x.deltas[i]) that its edit_leaf must feed with every finest tile it changes.
//   bool reads_finest(const XOp& op);
//   // The edit's finest tiles are checked against each other and against those of every other
//   // such edit (patch borders): an incremental build computes all of them when it computes any.
//   bool leaves_checked_together(const XOp& op);
//   // Build steps (runtime/exec/executor_state.h): once before any tile is read (its state
//   // goes into the Executor: heights, models, patches); on a finest tile in application
//   // order; on a coarser tile.
//   Status prepare(exec::Executor& x, size_t i, const XOp& op);
//   void edit_leaf(exec::Executor& x, const TileKey& k, size_t i, const XOp& op,
//                  exec::TileWork& w);
//   void edit_coarse(exec::Executor& x, const TileKey& k, size_t i, const XOp& op,
//                    exec::TileWork& w);
#include <array>
#include <iosfwd>
#include <optional>
#include <string>

#include "runtime/edit_enums.h"
#include "runtime/result.h"
#include "runtime/tile_key.h"

namespace r3dm {

class JsonWriter;
struct DatasetInfo;
struct PlanEdit;

namespace exec {
struct Executor;
struct TileWork;
}  // namespace exec

}  // namespace r3dm

// Declares the op_api functions for one op type.
#define R3DM_DECLARE_EDIT_OPS(XOp)                                                                 \
  namespace r3dm::ops {                                                                            \
  void write_json(JsonWriter& j, const PlanEdit& e, const XOp& op, bool for_hash);                 \
  void write_text(std::ostream& o, const PlanEdit& e, const XOp& op, const DatasetInfo& info);     \
  std::string input_file(const XOp& op);                                                           \
  double reach(const XOp& op);                                                                     \
  std::optional<double> target_height(const XOp& op, double x, double y);                          \
  std::optional<std::array<double, 2>> stands_at(const XOp& op);                                   \
  bool reads_finest(const XOp& op);                                                                \
  bool leaves_checked_together(const XOp& op);                                                     \
  Status prepare(exec::Executor& x, size_t i, const XOp& op);                                      \
  void edit_leaf(exec::Executor& x, const TileKey& k, size_t i, const XOp& op, exec::TileWork& w); \
  void edit_coarse(exec::Executor& x, const TileKey& k, size_t i, const XOp& op,                   \
                   exec::TileWork& w);                                                             \
  }

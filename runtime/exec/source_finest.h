#pragma once
// The source's finest surface, where a coarse level looks beyond its edits (coarse_tile.cc):
// there the edited finest surface is the source's, so a coarse level may move there only
// towards it. A finest tile this build computes gives its mesh as read; any other is read from
// the source on first use. Thread-safe (coarse tiles run on the -j threads), and the heights
// do not depend on the order of the calls: a deterministic function of the source.
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "runtime/tile_key.h"

namespace r3dm::exec {

struct Executor;

class SourceFinest {
 public:
  explicit SourceFinest(const Executor& x);
  ~SourceFinest();
  SourceFinest(const SourceFinest&) = delete;
  SourceFinest& operator=(const SourceFinest&) = delete;
  // The source's finest surface at (x, y), from a finest tile below `within` that the plan
  // rewrites (so its source bytes are among the inputs of within's file: an incremental build
  // keeps that file only while they are the same); nullopt elsewhere, or where the file cannot
  // be read (the caller then judges by the level as read).
  std::optional<double> height(double x, double y, const TileKey& within);

 private:
  struct Tile;
  const Tile* tile(const TileKey& k);
  const Executor& x_;
  std::mutex mu_;
  std::map<TileKey, std::unique_ptr<Tile>> tiles_;  // null: no such tile
  std::set<TileKey> planned_;                       // the finest tiles the plan rewrites
};

}  // namespace r3dm::exec

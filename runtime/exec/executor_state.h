#pragma once
// The build executor's working state, shared by its phases (leaves.cc: the finest level;
// file_job.cc: one output file; executor.cc: the order of things and publishing). Internal to
// runtime/: the public contract is runtime/executor.h.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <osg/Node>
#include <osg/ref_ptr>
#include <set>
#include <string>
#include <vector>

#include "runtime/exec/build_record.h"
#include "runtime/exec/source_finest.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/kernels/propagate.h"
#include "runtime/model_pieces.h"
#include "runtime/ops/height_edit.h"

namespace r3dm::exec {

class HashCache;

// What one output file's job produced.
struct FileResult {
  Status status;
  std::map<TileKey, Box3> boxes;  // new local bounds of every rewritten transform
  std::map<int, size_t> tiles;
  size_t moved = 0, added = 0;
  double zlo = 1e300, zhi = -1e300;
  // World x, y extent of the file's subtree (xmin ymin xmax ymax): its tiles' squares and
  // everything drawn in them and below (an inserted model reaches past its tiles' squares).
  std::array<double, 4> xy{1e300, 1e300, -1e300, -1e300};
  std::string sha_in, sha_out, sha_desc_in, sha_desc_out;
  bool unchanged = true;  // no transform of the file changed: the source file is kept as it is
  bool kept = false;      // taken from the previous build at OUT (its inputs did not change)
};

struct Executor {
  Executor(const Plan& p, const BuildOptions& o, std::filesystem::path source,
           std::filesystem::path staging_dir)
      : plan(p), opt(o), src(std::move(source)), staging(std::move(staging_dir)) {}

  const Plan& plan;
  const BuildOptions& opt;
  std::filesystem::path src, staging;                    // src: the source's real path
  std::map<size_t, ops::HeightEdit> heights;             // flatten, offset; a patch's region
  std::map<size_t, std::unique_ptr<DeltaField>> deltas;  // per edit that reads the finest level
  std::map<TileKey, TileWork> leaves;                    // phase 1 results
  std::map<TileKey, Box3> child_boxes;                   // rewritten, for parents' descriptors
  std::map<TileKey, std::pair<double, double>> child_z;  // world z range of a rewritten subtree
  std::map<TileKey, std::array<double, 4>> child_xy;     // world x, y extent of one (FileResult)
  // New geometry per level, inserted into the tiles it overlaps: models, and what a patch
  // modelled that is no longer terrain.
  std::map<size_t, std::map<int, std::vector<ModelPiece>>> models;
  std::map<size_t, std::map<TileKey, WorldMesh>> patches;  // per patch edit, per finest tile
  std::set<TileKey> patched;                               // finest tiles a patch changed
  // The source's finest surface, for coarse levels beyond their edits (set by leaves_phase).
  std::unique_ptr<SourceFinest> source_finest;
  // Incremental builds: the previous build at OUT, the files kept from it, and the finest tiles
  // that must still be computed (all when unset).
  std::filesystem::path previous_out;  // real path of OUT ("" when there is none)
  PreviousBuild previous;
  std::set<std::string> kept;
  std::set<std::string> elsewhere;  // plan files another shard builds
  std::optional<std::set<TileKey>> needed_leaves;
  // What each plan file is made from (input_hash.h): its source and descriptor hashes among
  // them, so that no file is hashed twice. Set before leaves_phase.
  const std::map<std::string, FileInputs>* inputs = nullptr;
  std::vector<std::string> edit_texts;  // plan_edit_texts(plan)
  // Hashes of files already read by an earlier build into this OUT (hash_cache.h); may be null.
  HashCache* hash_cache = nullptr;

  // A file of the source by its dataset-relative path; a symbolic link that leads out of the
  // source dataset is refused (a build must never read, and so never link, outside it).
  Result<std::filesystem::path> inside_source(const std::string& rel) const;
  Result<osg::ref_ptr<osg::Node>> read_source_node(const std::string& rel) const;
  Result<TileDescriptor> read_source_descriptor(const std::string& rel) const;
  // Every source file the plan reads (tiles, descriptors, dataset.xml): inside the source, a
  // regular file, within its size limit; checked before anything reads or hashes them.
  Status check_source_files() const;
  // A file of the previous build at OUT, refused unless it resolves inside OUT.
  Result<std::filesystem::path> inside_previous(const std::string& rel) const;

  std::array<double, 4> tile_box(const TileKey& k, double margin) const {
    const TileGrid& g = plan.info.grid;
    return {g.min_x(k) - margin, g.min_y(k) - margin, g.max_x(k) + margin, g.max_y(k) + margin};
  }
  // How far thin_flat may move a level's edited surface (outside the finest level's insides):
  // half the level's TIN bound (tin_error x sample spacing), leaving the other half to the
  // coarse levels' own approximation of the edits (coarse_tile.cc).
  double thin_budget(int level) const {
    return 0.5 * plan.info.tin_error * plan.info.sample_spacing(level);
  }

  // Phase 1 (leaves.cc): every finest-level tile of the plan, edited in order; snapshots for
  // propagation; patches' tile borders checked against their neighbours.
  Status leaves_phase();
  void thin_leaves();
  // One output file (file_job.cc): its transforms edited (coarse ones here, leaves from phase
  // 1), models inserted, descriptor and PagedLOD bounds updated, written into staging.
  FileResult file_job(const PlanFile& f);

 private:
  void edit_leaf(const TileKey& k, const std::vector<size_t>& edits, TileWork& w);
  Status check_patched_borders() const;
  // Each patched tile still a TIN over the ground its source covered (runtime/exec/patch_check.cc).
  Status check_patched_tins() const;
  Status edit_transform(const PlanTile& t, osg::MatrixTransform& mt, FileResult& r,
                        const std::string& path);
  // A coarse tile's edits (coarse_tile.cc): each outline followed to the level's error bound.
  void edit_coarse_tile(const PlanTile& t, TileWork& w);
  void insert_models(const PlanTile& t, osg::MatrixTransform& mt, const TileWork& w, FileResult& r);
  Result<TileDescriptor> update_descriptor(const PlanFile& f, FileResult& r);
};

}  // namespace r3dm::exec

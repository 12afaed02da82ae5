#include "runtime/exec/input_hash.h"

#include <algorithm>
#include <set>

#include "runtime/dataset.h"
#include "runtime/exec/hash_cache.h"
#include "runtime/sha256.h"
#include "runtime/version.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

namespace {

struct Hasher {
  const Plan& plan;
  const fs::path& src;
  HashCache* cache;
  std::map<std::string, std::string> file_sha;  // source file -> SHA-256 (cached)
  std::map<TileKey, std::pair<const PlanFile*, const PlanTile*>> tile_of;
  std::vector<std::string> edit_hashes;
  std::map<size_t, std::string> propagation_hash;  // per edit that reads finest tiles

  const std::string& sha(const std::string& rel) {
    auto it = file_sha.find(rel);
    if (it == file_sha.end())
      it = file_sha.emplace(rel, cache ? cache->sha(src / rel) : sha256_file(src / rel)).first;
    return it->second;
  }

  // A propagated or patch edit depends on every finest tile it reads: the tile's operations
  // (all edits on it, in order: the "before" of the propagated change) and its file's bytes.
  const std::string& propagation(size_t e) {
    auto it = propagation_hash.find(e);
    if (it != propagation_hash.end()) return it->second;
    Sha256 h;
    h.update(edit_hashes[e]);
    const auto& leaves = plan.edits[e].tiles_per_level.back();
    for (const TileKey& k : leaves)
      if (auto t = tile_of.find(k); t != tile_of.end())
        h.update(t->second.second->hash + sha(t->second.first->path));
    return propagation_hash[e] = h.hex();
  }
};

}  // namespace

std::map<std::string, FileInputs> file_inputs(const Plan& plan,
                                              const std::vector<std::string>& texts,
                                              const fs::path& src, HashCache* cache) {
  Hasher h{plan, src, cache, {}, {}, {}, {}};
  for (const std::string& t : texts) h.edit_hashes.push_back(sha256_hex(t));
  for (const PlanFile& f : plan.files)
    for (const PlanTile& t : f.tiles) h.tile_of[t.key] = {&f, &t};
  std::vector<const PlanFile*> order;
  for (const PlanFile& f : plan.files) order.push_back(&f);
  std::stable_sort(order.begin(), order.end(), [](const PlanFile* a, const PlanFile* b) {
    return a->key.level > b->key.level;
  });
  std::map<TileKey, std::string> by_key;  // inputs hash of each plan file, by its tile
  std::map<std::string, FileInputs> out;
  const int leaf = plan.info.grid.leaf_level;
  for (const PlanFile* f : order) {
    FileInputs in;
    in.tool = version();
    in.dataset = h.sha("dataset.xml");
    in.source = h.sha(f->path);
    in.descriptor = h.sha(plan.info.descriptor_path(f->key));
    std::set<size_t> seen;
    for (const PlanTile& t : f->tiles)
      for (size_t e : t.edits)
        if (seen.insert(e).second) {
          in.ops.push_back({plan.edits[e].id, h.edit_hashes[e]});
          if (reads_finest(plan.edits[e]))
            in.propagation.push_back({plan.edits[e].id, h.propagation(e)});
        }
    if (f->key.level + 1 < leaf)
      for (int c = 0; c < 4; ++c) {
        const TileKey ck = f->key.child(c);
        const std::string path = plan.info.file_path(ck);
        if (auto it = by_key.find(ck); it != by_key.end())
          in.children.push_back({path, it->second});
        else if (fs::exists(src / path))
          in.children.push_back(
              {path, "source:" + h.sha(path) + h.sha(plan.info.descriptor_path(ck))});
      }
    Sha256 all;
    all.update(in.tool + "\n" + in.dataset + "\n" + in.source + "\n" + in.descriptor + "\n");
    for (const PlanTile& t : f->tiles) all.update(t.hash + "\n");
    for (const auto& [id, p] : in.propagation) all.update("propagation " + p + "\n");
    for (const auto& [path, c] : in.children) all.update("child " + path + " " + c + "\n");
    in.hash = all.hex();
    by_key[f->key] = in.hash;
    out[f->path] = std::move(in);
  }
  return out;
}

}  // namespace r3dm::exec

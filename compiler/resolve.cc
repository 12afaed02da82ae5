#include "compiler/resolve.h"

#include <algorithm>
#include <map>

#include "compiler/crs.h"
#include "compiler/resolver.h"
#include "compiler/validate.h"
#include "runtime/dataset.h"

namespace r3dm {

namespace {

// The files and transforms to rewrite: every tile of every edit, by the file that holds it; each
// transform's edits in application order.
void add_files(Plan& plan) {
  const DatasetInfo& info = plan.info;
  std::map<std::string, PlanFile> files;
  std::map<std::pair<std::string, TileKey>, size_t> tile_index;
  for (size_t i = 0; i < plan.edits.size(); ++i)
    for (const auto& level : plan.edits[i].tiles_per_level)
      for (const TileKey& k : level) {
        const TileKey fk = info.file_key(k);
        const std::string path = info.file_path(fk);
        PlanFile& f = files[path];
        f.key = fk;
        f.path = path;
        auto [it, fresh] = tile_index.emplace(std::make_pair(path, k), f.tiles.size());
        if (fresh) f.tiles.push_back(PlanTile{k, k.name(), {}, ""});
        f.tiles[it->second].edits.push_back(i);
      }
  for (auto& [path, f] : files) {
    std::sort(f.tiles.begin(), f.tiles.end(),
              [](const PlanTile& a, const PlanTile& b) { return a.key < b.key; });
    plan.files.push_back(std::move(f));
  }
}

}  // namespace

std::optional<Plan> plan_manifest_file(const std::string& manifest, const std::string& dataset_dir,
                                       Diagnostics& diags) {
  Manifest m;
  if (!load_manifest(manifest, ValidateOptions{}, diags, m)) return std::nullopt;
  return resolve(m, dataset_dir, diags);
}

std::optional<Plan> resolve(const Manifest& m, const std::string& dataset_dir, Diagnostics& diags) {
  auto ds = Dataset::open(dataset_dir);
  if (!ds.ok()) {
    diags.error(Loc{}, ds.status().message());
    return std::nullopt;
  }
  if (m.crs.empty()) {
    // (Validation has already said so at every key that needs it; a manifest of GeoJSON
    // footprints alone gets here: their files place the polygons, heights still need a CRS.)
    const std::string ds_crs = compound_crs(ds->info.hcs, ds->info.vcs);
    diags.error(Loc{}, m.path +
                           ": the manifest has no 'crs', the CRS of its heights and positions "
                           "(a GeoJSON footprint's own CRS places only its polygons); add one at "
                           "the top, e.g. the dataset's: crs = \"" +
                           (ds_crs.size() > 80 ? ds_crs.substr(0, 77) + "..." : ds_crs) + "\"");
    return std::nullopt;
  }
  Resolver r(m, *ds, diags);
  Plan plan;
  plan.dataset = dataset_dir;
  plan.info = ds->info;
  plan.manifest = m.path;
  plan.manifest_hash = m.canonical_sha256;  // content, not the file as spelled or commented
  bool ok = true;
  for (const Edit& e : m.edits) {
    if (!e.enabled) continue;
    ok = std::visit([&](const auto& body) { return resolve_edit(r, e, body, plan.edits); },
                    e.body) &&
         ok;
  }
  // A corrupt or missing file the edits needed: an error naming it, never a silent gap.
  for (const std::string& e : r.view.errors()) diags.error(Loc{}, e);
  if (!ok || !r.view.errors().empty()) return std::nullopt;
  r.overlaps(plan.edits);
  add_files(plan);
  hash_plan(plan);
  return plan;
}

}  // namespace r3dm

#include "cli/commands.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/progress.h"
#include "runtime/crs_name.h"
#include "runtime/dataset.h"
#include "runtime/inspect.h"
#include "runtime/picture.h"
#include "runtime/snapshot.h"
#include "runtime/synth/synth.h"

namespace r3dm::cli {

namespace fs = std::filesystem;

namespace {

void print_synth_summary(const SynthSummary& s, const fs::path& out) {
  size_t tiles = 0, files = 0, verts = 0, tris = 0;
  for (const auto& [L, lv] : s.levels)
    tiles += lv.tiles, files += lv.files, verts += lv.vertices, tris += lv.triangles;
  say("synth: wrote %zu tiles in %zu files over %zu levels (%d..%d) to %s: %zu vertices, %zu "
      "triangles, %.1f MiB, "
      "extent x %.1f..%.1f y %.1f..%.1f z %.1f..%.1f m; TIN vertical error <= %.3f m at the finest "
      "level "
      "(proportional to each level's sample spacing); %.1f s.\n",
      tiles, files, s.levels.size(), s.levels.begin()->first, s.levels.rbegin()->first,
      out.string().c_str(), verts, tris, double(s.bytes) / (1024.0 * 1024.0), s.extent[0],
      s.extent[3], s.extent[1], s.extent[4], s.extent[2], s.extent[5], s.max_tin_error, s.seconds);
  if (!s.building_footprints.empty())
    say("synth: raised %zu building blobs; footprints in %s\n", s.building_footprints.size(),
        s.buildings_geojson.string().c_str());
  if (s.nodata_filled > 0)
    say("synth: filled %.1f %% nodata of the finest level's samples (GDALFillNodata, smooth "
        "interpolation)\n",
        100.0 * s.nodata_filled);
  if (!s.source_crs.empty())
    say("synth: the raster's CRS %s is in %s; the dataset uses the same projection in metres: %s\n",
        s.source_crs.c_str(), s.source_unit.c_str(), crs_display_name(s.hcs).c_str());
  else
    detail("synth: dataset CRS %s\n", crs_display_name(s.hcs).c_str());
}

// The program's path: `name` itself when it holds a '/', else the first executable on PATH.
std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "";
  for (size_t i = 0; i <= p.size();) {
    size_t j = p.find(':', i);
    if (j == std::string::npos) j = p.size();
    const std::string d = p.substr(i, j - i), f = (d.empty() ? "." : d) + "/" + name;
    if (access(f.c_str(), X_OK) == 0 && fs::is_regular_file(f)) return f;
    i = j + 1;
  }
  return "";
}

void print_problems(const InspectReport& r) {
  for (const Problem& p : r.problems)
    std::printf("%s%s%s: error: %s\n", p.file.c_str(), p.node.empty() ? "" : ": ", p.node.c_str(),
                p.message.c_str());
}

}  // namespace

int check_dataset(const char* command, const std::string& dir) {
  auto ds = Dataset::open(dir);
  if (ds.ok()) return -1;
  std::fprintf(stderr, "r3dm-edit %s: error: %s\n", command, ds.status().message().c_str());
  // A dataset.xml that is malformed, or lists what is not there, is bad input like a corrupt
  // tile (1); only a failure to read it is an I/O error (3).
  return ds.status().input() ? exit_code::kFailed : exit_code::kRuntime;
}

int synth(int argc, char** argv) {
  CLI::App app{
      "Make an R3DM dataset from an elevation raster, or from the procedural demo terrain without "
      "--dem."};
  app.name("r3dm-edit synth");
  SynthOptions o;
  std::string out;
  std::vector<double> extent;
  app.add_option("--out", out, "dataset folder to create")->required();
  app.add_option("--dem", o.dem,
                 "elevation raster (any GDAL format, projected CRS, any linear unit)");
  app.add_option("--ortho", o.ortho,
                 "RGB orthophoto for the textures (default: hillshade + colour ramp)");
  app.add_option("--levels", o.levels,
                 "number of levels including the leaf level (default: up to 2x2 root tiles)");
  app.add_option("--format", o.format, "tile file format")->check(CLI::IsMember({"osgb", "ive"}));
  app.add_option("--extent", extent, "xmin ymin xmax ymax in the dataset CRS (metres)")
      ->expected(4);
  app.add_option("--seed", o.seed, "noise seed of the procedural terrain");
  app.add_option("--leaf-level", o.leaf_level, "quadtree level of the finest tiles");
  app.add_option("--leaf-size", o.leaf_size, "side of a finest-level tile in metres");
  app.add_option("--grid-cells", o.grid_cells,
                 "height samples per tile side (default: from the DEM resolution)");
  app.add_option("--texture-size", o.texture_size, "texels per tile side (power of two)");
  app.add_option("--tin-error", o.tin_error,
                 "TIN vertical error bound as a fraction of the sample spacing");
  app.add_option("--date", o.date, "meta/date written into descriptors (ISO 8601)");
  app.add_option("-j,--jobs", o.jobs, "worker threads (output is identical for any value)");
  app.add_flag("--force", o.force, "replace an existing dataset at --out");
  std::string buildings_geojson;
  app.add_option("--buildings", o.buildings, "raise this many building blobs (city benchmarks)");
  app.add_option("--buildings-geojson", buildings_geojson,
                 "where their footprints go (default OUT-buildings.geojson)");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  o.out = out;
  o.buildings_geojson = buildings_geojson;
  if (!extent.empty()) o.extent = std::array<double, 4>{extent[0], extent[1], extent[2], extent[3]};
  if (Status s = check_synth_options(o); !s.ok()) {
    std::fprintf(stderr, "r3dm-edit synth: error: %s\n", s.message().c_str());
    return exit_code::kUsage;
  }
  ProgressPrinter progress;
  o.progress = progress.fn();
  auto r = r3dm::synth(o);
  progress.finish();
  if (!r.ok()) {
    std::fprintf(stderr, "r3dm-edit synth: error: %s\n", r.status().message().c_str());
    return exit_code::kRuntime;
  }
  print_synth_summary(*r, o.out);
  return exit_code::kOk;
}

int inspect(int argc, char** argv) {
  CLI::App app{
      "Describe an R3DM dataset: levels, tiles, files, vertices, triangles, extent, CRS, size."};
  app.name("r3dm-edit inspect");
  std::string dir;
  bool json = false, check = false;
  app.add_option("DATASET", dir, "dataset folder (holding dataset.xml)")->required();
  app.add_flag("--json", json, "machine-readable output");
  app.add_flag("--check", check,
               "verify links, names, structure, descriptors and cracks; exit 1 on any problem");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (int rc = check_dataset("inspect", dir); rc >= 0) return rc;
  ProgressPrinter progress(json);
  auto r = r3dm::inspect(dir, check, progress.fn());
  progress.finish();
  if (!r.ok()) {
    std::fprintf(stderr, "r3dm-edit inspect: error: %s\n", r.status().message().c_str());
    return r.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  if (json) {
    std::fputs(report_json(*r).c_str(), stdout);
  } else {
    if (!quiet()) std::fputs(format_report(*r, dir).c_str(), stdout);  // (-q: problems only)
    print_problems(*r);
    if (check && !(quiet() && r->problems.empty()))
      std::printf("check: %s\n",
                  r->problems.empty()
                      ? "ok"
                      : (std::to_string(r->problems.size()) + " problem(s)").c_str());
  }
  return r->problems.empty() ? exit_code::kOk : exit_code::kFailed;
}

int snapshot(int argc, char** argv) {
  CLI::App app{
      "Write a top-down hillshade PNG of one level of a dataset: how the before/after pictures in "
      "docs/ are made."};
  app.name("r3dm-edit snapshot");
  std::string dir, out;
  std::vector<double> bbox;
  SnapshotOptions o;
  app.add_option("DATASET", dir, "dataset folder")->required();
  app.add_option(
         "--out", out,
         "picture to write: .png or .jpg (with a world file .pgw/.jgw and a .prj beside it)")
      ->required();
  app.add_option("--level", o.level, "level to draw (default: the finest)");
  app.add_option("--bbox", bbox,
                 "xmin ymin xmax ymax in the dataset CRS (default: the whole extent)")
      ->expected(4);
  app.add_option("--pixel", o.pixel, "metres per pixel");
  std::vector<double> zrange;
  app.add_option("--zrange", zrange,
                 "MIN MAX: the colour range in metres (default: the dataset's heights); "
                 "give before and after pictures the same range")
      ->expected(2);
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (!(o.pixel > 0) || !std::isfinite(o.pixel)) {
    std::fprintf(stderr, "r3dm-edit snapshot: --pixel must be a finite number of metres above 0\n");
    return exit_code::kUsage;
  }
  for (double v : bbox)
    if (!std::isfinite(v)) {
      std::fprintf(stderr, "r3dm-edit snapshot: --bbox values must be finite numbers\n");
      return exit_code::kUsage;
    }
  if (!bbox.empty()) o.bbox = {bbox[0], bbox[1], bbox[2], bbox[3]};
  if (!zrange.empty()) {
    if (!(zrange[1] > zrange[0]) || !std::isfinite(zrange[0]) || !std::isfinite(zrange[1])) {
      std::fprintf(stderr, "r3dm-edit snapshot: --zrange MIN MAX needs MIN < MAX\n");
      return exit_code::kUsage;
    }
    o.zrange = std::array<double, 2>{zrange[0], zrange[1]};
  }
  if (auto f = image_format(out); !f.ok()) {
    std::fprintf(stderr, "r3dm-edit snapshot: error: %s\n", f.status().message().c_str());
    return exit_code::kUsage;
  }
  if (int rc = check_dataset("snapshot", dir); rc >= 0) return rc;
  if (auto ds = Dataset::open(dir);
      ds.ok() && o.level >= 0 &&
      (o.level < ds->info.root_level || o.level > ds->info.grid.leaf_level)) {
    std::fprintf(stderr, "r3dm-edit snapshot: --level %d is outside the dataset's levels %d..%d\n",
                 o.level, ds->info.root_level, ds->info.grid.leaf_level);
    return exit_code::kUsage;
  }
  if (Status s = r3dm::snapshot(dir, o, out); !s.ok()) {
    std::fprintf(stderr, "r3dm-edit snapshot: error: %s\n", s.message().c_str());
    return s.input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  say("snapshot: wrote %s\n", out.c_str());
  return exit_code::kOk;
}

int view(int argc, char** argv) {
  CLI::App app{
      "Open a dataset in osgviewer through its root.osgb (one Group of the root tiles' "
      "PagedLODs)."};
  app.name("r3dm-edit view");
  std::string dir, viewer = "osgviewer";
  app.add_option("DATASET", dir, "dataset folder")->required();
  app.add_option("--viewer", viewer, "the viewer program, given root.osgb as its argument");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (int rc = check_dataset("view", dir); rc >= 0) return rc;
  // Datasets made before root.osgb existed: the root tiles themselves, as osgviewer takes them.
  std::vector<std::string> files;
  if (const fs::path root = fs::path(dir) / "root.osgb"; fs::is_regular_file(root)) {
    files.push_back(root.string());
  } else {
    auto ds = Dataset::open(dir);
    for (const TileKey& k : ds->info.roots) files.push_back(ds->file(k).string());
    say("view: %s has no root.osgb (made by an older r3dm-edit): opening its %zu root tiles\n",
        dir.c_str(), files.size());
  }
  const std::string program = find_program(viewer);
  if (program.empty()) {
    std::fprintf(stderr,
                 "r3dm-edit view: %s is not installed (not on PATH); on Debian install it with: "
                 "sudo apt-get install openscenegraph\n",
                 viewer.c_str());
    return exit_code::kRuntime;
  }
  std::string arg0 = viewer;
  std::vector<char*> args = {arg0.data()};
  for (std::string& f : files) args.push_back(f.data());
  args.push_back(nullptr);
  detail("view: %s %s\n", program.c_str(), files.front().c_str());
  std::fflush(stdout);
  execv(program.c_str(), args.data());
  std::fprintf(stderr, "r3dm-edit view: cannot start %s: %s\n", program.c_str(),
               std::strerror(errno));
  return exit_code::kRuntime;
}

int demo(int argc, char** argv) {
  CLI::App app{
      "The main job on the procedural sample dataset: synth, inspect --check, validate, plan and "
      "build "
      "the airfield example (edits/airfield.toml), inspect --check the result."};
  app.name("r3dm-edit demo");
  std::string work = "build/demo", manifest = "edits/airfield.toml";
  int jobs = 2;
  app.add_option("--work", work, "folder for the demo's datasets");
  app.add_option("--manifest", manifest, "the edit manifest to build");
  app.add_option("-j,--jobs", jobs, "worker threads");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (std::error_code ec; !fs::exists(manifest, ec)) {
    // The default is the source tree's example: from another folder, next to the program's
    // build folder (build/r3dm-edit -> edits/airfield.toml); checked before the minutes of synth.
    const fs::path beside = fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path() /
                            "edits" / "airfield.toml";
    if (!app.count("--manifest") && !ec && fs::exists(beside, ec)) {
      manifest = beside.string();
    } else {
      std::fprintf(stderr,
                   "r3dm-edit demo: %s: does not exist (run the demo from the r3dm-edit source "
                   "folder, as ./dev demo does, or give --manifest)\n",
                   manifest.c_str());
      return exit_code::kFailed;
    }
  }
  const fs::path dataset = fs::path(work) / "dataset", edited = fs::path(work) / "edited";
  say("== 1. synth: the procedural sample dataset\n");
  SynthOptions o;
  o.out = dataset;
  o.force = true;
  o.jobs = jobs;
  ProgressPrinter progress;
  o.progress = progress.fn();
  auto s = r3dm::synth(o);
  progress.finish();
  if (!s.ok()) {
    std::fprintf(stderr, "demo: synth failed: %s\n", s.status().message().c_str());
    return exit_code::kRuntime;
  }
  print_synth_summary(*s, dataset);
  auto r = r3dm::inspect(dataset, true);
  if (!r.ok() || !r->problems.empty()) {
    std::fprintf(stderr, "demo: the synthesized dataset fails inspect --check\n");
    return exit_code::kFailed;
  }
  say("\n== 2. inspect --check\n");
  say("%s", format_report(*r, dataset).c_str());
  say("check: ok\n");
  say("\n== 3. validate, plan, build %s\n", manifest.c_str());
  std::string jobs_text = std::to_string(jobs);
  std::vector<std::string> v_args = {"validate", manifest, "--dataset", dataset.string()};
  std::vector<std::string> p_args = {"plan", manifest, "--dataset", dataset.string()};
  std::vector<std::string> b_args = {"build", manifest,        "--dataset", dataset.string(),
                                     "--out", edited.string(), "-j",        jobs_text};
  auto call = [](int (*fn)(int, char**), std::vector<std::string> args) {
    std::vector<char*> av;
    for (std::string& a : args) av.push_back(a.data());
    return fn(int(av.size()), av.data());
  };
  if (int rc = call(validate, v_args); rc != 0) return rc;
  // (The plan is plan's output, not a progress message: -q shows none of it; build resolves the
  // same plan again anyway.)
  if (!quiet())
    if (int rc = call(plan, p_args); rc != 0) return rc;
  if (int rc = call(build, b_args); rc != 0) return rc;
  auto e = r3dm::inspect(edited, true);
  if (!e.ok()) {
    std::fprintf(stderr, "demo: inspect of the edited dataset failed: %s\n",
                 e.status().message().c_str());
    return exit_code::kRuntime;
  }
  print_problems(*e);
  say("\n== 4. inspect --check of the edited dataset: %s\n", e->problems.empty() ? "ok" : "FAILED");
  say("\nThe sample dataset is in %s\nThe edited dataset is in %s\nView it with: r3dm-edit view "
      "%s\n",
      fs::absolute(dataset).string().c_str(), fs::absolute(edited).string().c_str(),
      fs::absolute(edited).string().c_str());
  return e->problems.empty() ? exit_code::kOk : exit_code::kFailed;
}

}  // namespace r3dm::cli

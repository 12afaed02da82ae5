// The manifest and build commands: validate, fmt, schema, plan, build, select, extract.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/progress.h"
#include "compiler/canonical.h"
#include "compiler/manifest.h"
#include "compiler/resolve.h"
#include "compiler/schema_gen.h"
#include "compiler/select.h"
#include "compiler/validate.h"
#include "compiler/writer.h"
#include "runtime/dataset.h"
#include "runtime/executor.h"
#include "runtime/extract.h"
#include "runtime/input_file.h"
#include "runtime/plan.h"
#include "runtime/safe_write.h"

namespace r3dm::cli {

namespace fs = std::filesystem;

// The dataset a manifest is planned against: --dataset, else the manifest's own 'dataset' key,
// relative to the manifest's folder as the operating system resolves it: through a symlinked
// folder LINK, LINK/.. is the target's parent, not the link's (as for the files the manifest
// names). Spelled as written, shortened, where that names the same folder.
std::string dataset_for(const Manifest& m, const std::string& given) {
  if (!given.empty()) return given;
  if (m.dataset.empty()) return "";
  const fs::path joined = fs::path(m.path).parent_path() / m.dataset;
  const fs::path lexical = joined.lexically_normal();
  std::error_code e1, e2;
  const fs::path physical = fs::weakly_canonical(joined, e1);
  if (!e1 && fs::weakly_canonical(lexical, e2) != physical) return physical.string();
  return lexical.string();
}

int validate(int argc, char** argv) {
  CLI::App app{"Check manifests. Prints every problem as path:line:col: error: message, or 'ok'."};
  app.name("r3dm-edit validate");
  std::vector<std::string> files;
  std::string dataset;
  bool outside = false;
  app.add_option("MANIFEST", files, "manifest files (.toml or .xml)")->required();
  app.add_option("--dataset", dataset,
                 "also resolve each manifest against this dataset, as plan does (default: the "
                 "manifest's 'dataset')");
  app.add_flag("--allow-outside-paths", outside,
               "allow model and GeoJSON files outside the manifest's folder");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (!dataset.empty())
    if (int rc = check_dataset("validate", dataset); rc >= 0) return rc;
  bool failed = false;
  for (const std::string& f : files) {
    Diagnostics d;
    Manifest m;
    const bool ok = load_manifest(f, ValidateOptions{outside}, d, m);
    // With a dataset (--dataset or the manifest's own key), the same resolve as plan: the same
    // "wholly outside" errors and "partly outside" warnings.
    if (const std::string ds = ok ? dataset_for(m, dataset) : ""; !ds.empty()) {
      if (auto opened = Dataset::open(ds); dataset.empty() && !opened.ok()) {
        // The manifest's own dataset may not be made yet: the manifest alone is still checked.
        if (!quiet())
          std::fprintf(stderr, "%s: warning: its dataset does not open (%s); checked without it\n",
                       f.c_str(), opened.status().message().c_str());
      } else {
        detail("validate: %s against %s\n", f.c_str(), ds.c_str());
        resolve(m, ds, d);
      }
    }
    std::fputs(rendered(d).c_str(), stderr);
    if (d.has_errors()) {
      failed = true;
      std::fprintf(stderr, "%s: %zu error(s), %zu warning(s)\n", f.c_str(), d.error_count(),
                   d.warning_count());
    } else {
      say("%s: ok (%zu edit(s)%s)\n", f.c_str(), m.edits.size(),
          d.warning_count() ? (", " + std::to_string(d.warning_count()) + " warning(s)").c_str()
                            : "");
    }
  }
  return failed ? exit_code::kFailed : exit_code::kOk;
}

int fmt(int argc, char** argv) {
  CLI::App app{
      "Print a manifest in the canonical form (stable key order, fixed numbers, one vertex per "
      "line)."};
  app.name("r3dm-edit fmt");
  std::string file, to;
  bool check = false, in_place = false, drop_comments = false, outside = false;
  app.add_option("MANIFEST", file, "manifest file (.toml or .xml)")->required();
  app.add_option("--to", to, "convert to this syntax")->check(CLI::IsMember({"toml", "xml"}));
  app.add_flag("--check", check,
               "exit 1 when the file is not canonical (comments allowed), saying so; print no "
               "manifest");
  app.add_flag("-i,--in-place", in_place,
               "rewrite the file (with --to: write the converted file beside it)");
  app.add_flag("--drop-comments", drop_comments, "allow -i / --to to drop comments");
  app.add_flag("--allow-outside-paths", outside, "as for validate");
  bool syntax_only = false;
  app.add_flag("--syntax-only", syntax_only,
               "check keys and types only, read no input file: for git's textconv, which passes a "
               "temporary copy of the manifest without its GeoJSON and models "
               "(docs/workflows/review.md); a manifest with errors is printed as it is");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  Diagnostics d;
  Manifest m;
  SyntaxTree tree;
  const bool loaded = syntax_only ? parse_manifest_file(file, tree, d) && check_types(tree, d)
                                  : load_manifest(file, ValidateOptions{outside}, d, m, &tree);
  if (!loaded && syntax_only && !check && !in_place && to.empty()) {
    // A textconv must not fail: git would show no diff at all ("unable to read files to diff"),
    // least of all of the change that broke the manifest. Its text as it is, then.
    std::fputs(rendered(d).c_str(), stderr);
    if (auto raw = read_input_file(file, InputKind::kManifest); raw.ok()) {
      std::fputs(raw->c_str(), stdout);
      return exit_code::kOk;
    }
    return exit_code::kFailed;
  }
  if (!loaded) {
    std::fputs(rendered(d).c_str(), stderr);
    std::fprintf(stderr, "r3dm-edit fmt: %s has errors; fix them first\n", file.c_str());
    return exit_code::kFailed;
  }
  const std::string target = to.empty() ? tree.syntax : to;
  const std::string text = target == "xml" ? write_xml(tree) : write_toml(tree);
  if (check) {
    if (target != tree.syntax) {
      std::fprintf(stderr,
                   "r3dm-edit fmt: --check compares a file with its own syntax; drop --to\n");
      return exit_code::kUsage;
    }
    // (The canonical form ends its lines with LF: a CRLF file is rewritten by fmt -i.)
    const bool crlf = tree.source && tree.source->text.find('\r') != std::string::npos;
    if (!crlf && strip_comments(tree) == text) return exit_code::kOk;
    if (tree.comments.empty())
      std::fprintf(stderr, "%s: not in canonical form; run: r3dm-edit fmt -i %s\n", file.c_str(),
                   file.c_str());
    else  // (fmt -i would drop them: it refuses to)
      std::fprintf(stderr,
                   "%s: not in canonical form; 'r3dm-edit fmt %s | diff %s -' shows where (its "
                   "%zu comment(s) are allowed; fmt -i would drop them: move them into 'note' "
                   "keys first, or edit by hand)\n",
                   file.c_str(), file.c_str(), file.c_str(), tree.comments.size());
    return exit_code::kFailed;
  }
  if (in_place) {
    if (!tree.comments.empty() && !drop_comments) {
      std::fprintf(stderr,
                   "%s:%d:%d: error: fmt would drop %zu comment(s); move them into 'note' or "
                   "'description' keys, "
                   "or pass --drop-comments\n",
                   file.c_str(), tree.comments[0].line, tree.comments[0].col, tree.comments.size());
      return exit_code::kFailed;
    }
    fs::path out = file;
    if (target != tree.syntax) out.replace_extension("." + target);
    if (target != tree.syntax && fs::exists(out)) {
      std::fprintf(stderr, "r3dm-edit fmt: %s exists; remove it first\n", out.string().c_str());
      return exit_code::kFailed;
    }
    // A new file under a unique name, renamed over the manifest: never written into (it may be
    // a hard link), never through a leftover temporary name.
    if (Status s = write_file_atomic(out, text); !s.ok()) {
      std::fprintf(stderr, "r3dm-edit fmt: %s\n", s.message().c_str());
      return exit_code::kRuntime;
    }
    return exit_code::kOk;
  }
  if (!tree.comments.empty() && !syntax_only)  // a textconv drops comments on purpose
    std::fprintf(stderr, "%s: warning: the output has no comments (%zu in the source)\n",
                 file.c_str(), tree.comments.size());
  std::fputs(text.c_str(), stdout);
  return exit_code::kOk;
}

int schema(int argc, char** argv) {
  CLI::App app{
      "Print the manifest schemas generated from the key declarations (what schemas/ holds)."};
  app.name("r3dm-edit schema");
  bool json = false, xsd = false;
  app.add_flag("--json", json, "JSON Schema of the TOML form (schemas/manifest.schema.json)");
  app.add_flag("--xsd", xsd, "XML Schema of the XML form (schemas/manifest.xsd)");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (json == xsd) {
    std::fprintf(stderr, "r3dm-edit schema: give exactly one of --json and --xsd\n");
    return exit_code::kUsage;
  }
  std::fputs((json ? manifest_json_schema() : manifest_xsd()).c_str(), stdout);
  return exit_code::kOk;
}

int load_and_resolve(const char* command, const std::string& file, const std::string& dataset,
                     bool outside, std::optional<Plan>& plan, SyntaxTree* tree,
                     std::string* dataset_used) {
  Diagnostics d;
  Manifest m;
  if (!load_manifest(file, ValidateOptions{outside}, d, m, tree)) {
    std::fputs(rendered(d).c_str(), stderr);
    return exit_code::kFailed;
  }
  const std::string ds = dataset_for(m, dataset);
  if (ds.empty()) {
    std::fprintf(stderr, "r3dm-edit %s: no dataset: pass --dataset DIR or set 'dataset' in %s\n",
                 command, file.c_str());
    return exit_code::kUsage;
  }
  if (int rc = check_dataset(command, ds); rc >= 0) return rc;
  detail("%s: %s against %s\n", command, file.c_str(), ds.c_str());
  if (dataset_used) *dataset_used = ds;
  plan = resolve(m, ds, d);
  std::fputs(rendered(d).c_str(), stderr);
  return plan ? -1 : exit_code::kFailed;
}

int plan(int argc, char** argv) {
  CLI::App app{
      "Resolve a manifest against a dataset and print the plan: per edit its resolved parameters, "
      "tiles per "
      "level, and the files and transform nodes to rewrite."};
  app.name("r3dm-edit plan");
  std::string file, dataset;
  bool json = false, outside = false;
  app.add_option("MANIFEST", file, "manifest file (.toml or .xml)")->required();
  app.add_option("--dataset", dataset, "dataset folder (default: the manifest's 'dataset')");
  app.add_flag("--json", json, "stable machine-readable plan (docs/plan-format.md)");
  std::string out;
  app.add_option("--out", out,
                 "write the reviewed plan (the plan and the content hash of every input) for "
                 "'build --plan'");
  app.add_flag("--allow-outside-paths", outside, "as for validate");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (!out.empty()) return write_reviewed_plan(file, dataset, outside, out);
  std::optional<Plan> p;
  if (int rc = load_and_resolve("plan", file, dataset, outside, p); rc >= 0) return rc;
  std::fputs((json ? plan_json(*p) : plan_text(*p)).c_str(), stdout);
  return exit_code::kOk;
}

int build(int argc, char** argv) {
  CLI::App app{
      "Bake a manifest's edits through every level of detail into a new dataset at --out (staged, "
      "then "
      "published by rename; the source dataset is only read)."};
  app.name("r3dm-edit build");
  std::string file, dataset, out;
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  bool outside = false, no_wait = false, clean = false;
  std::string shard;
  std::string reviewed;
  app.add_option("MANIFEST", file,
                 "manifest file (.toml or .xml); with --plan, the plan's by default");
  app.add_option("--plan", reviewed,
                 "apply exactly this reviewed plan ('plan --out'): refused (exit 1, naming "
                 "what changed) when any input differs now");
  app.add_option("--dataset", dataset, "source dataset (default: the manifest's 'dataset')");
  app.add_flag("--clean", clean,
               "rebuild every file instead of keeping those whose inputs did not change since the "
               "previous build at --out");
  app.add_option("--shard", shard,
                 "I/N: build share I (1..N) of the output files only, into a partial OUT for "
                 "'r3dm-edit merge' "
                 "(docs/workflows/scale.md)");
  app.add_flag("--no-wait", no_wait,
               "if another build of --out is running, fail (exit 3) instead of waiting for it");
  app.add_option("--out", out, "output dataset folder (replaced if it is a previous build output)")
      ->required();
  app.add_option("-j,--jobs", jobs, "worker threads (the output is identical for any value)")
      ->check(CLI::Range(1, 256));
  app.add_flag("--allow-outside-paths", outside, "as for validate");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (file.empty() && reviewed.empty()) {
    std::fprintf(stderr, "r3dm-edit build: give MANIFEST or --plan PLAN.json\n");
    return exit_code::kUsage;
  }
  std::optional<Plan> p;
  if (!reviewed.empty()) {
    if (int rc = load_reviewed_plan(reviewed, file, dataset, outside, p); rc >= 0) return rc;
  } else if (int rc = load_and_resolve("build", file, dataset, outside, p); rc >= 0) {
    return rc;
  }
  BuildOptions o;
  o.out = out;
  o.jobs = jobs;
  o.wait = !no_wait;
  o.clean = clean;
  if (!shard.empty()) {
    int i = 0, n = 0;
    char tail = 0;
    // (N up to kMaxShards: a batch array larger than that is no use, and the share of each
    // costs memory by N.)
    constexpr int kMaxShards = 10000;
    if (std::sscanf(shard.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n ||
        n > kMaxShards) {
      std::fprintf(stderr,
                   "r3dm-edit build: --shard must be I/N with 1 <= I <= N <= %d, not '%s'\n",
                   kMaxShards, shard.c_str());
      return exit_code::kUsage;
    }
    o.shard_index = i - 1, o.shard_count = n;
  }
  o.note = [](const std::string& m) {
    if (!quiet()) std::fprintf(stderr, "r3dm-edit build: %s\n", m.c_str());
  };
  ProgressPrinter progress;
  o.progress = progress.fn();
  // Test hook: end the process abruptly after N rewritten files, as a kill would.
  if (const char* n = std::getenv("R3DM_TEST_ABORT_AFTER_FILES")) {
    const size_t limit = size_t(std::atoll(n));
    o.after_file = [limit](size_t done) {
      if (done >= limit) std::_Exit(137);
    };
  }
  auto r = r3dm::build(*p, o);
  progress.finish();
  if (!r.ok()) {
    std::fprintf(stderr, "r3dm-edit build: error: %s\n", r.status().message().c_str());
    return r.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  for (const std::string& m : r->recovered)
    if (!quiet()) std::fprintf(stderr, "r3dm-edit build: recovered: %s\n", m.c_str());
  say("build: %zu rebuilt, %zu kept; %zu linked, %zu copied; tiles rewritten per level:",
      r->files_rewritten, r->files_kept, r->files_linked, r->files_copied);
  for (const auto& [lv, n] : r->tiles_per_level) say(" %d:%zu", lv, n);
  say("; %zu vertices moved, %zu triangles added; %.2f s\nthe edited dataset is in %s\n",
      r->vertices_moved, r->triangles_added, r->seconds, fs::absolute(out).string().c_str());
  return exit_code::kOk;
}

namespace {

// --bbox / --footprint / --crs, shared by select and extract.
struct AreaArgs {
  std::string dataset, footprint, crs;
  std::vector<double> bbox;
  void add(CLI::App& app) {
    app.add_option("DATASET", dataset, "dataset folder")->required();
    auto* b = app.add_option("--bbox", bbox, "xmin ymin xmax ymax")->expected(4);
    auto* f = app.add_option("--footprint", footprint, "a .geojson or .wkt file");
    b->excludes(f);
    app.add_option("--crs", crs, "CRS of --bbox or a WKT footprint (default: the dataset's)");
  }
  // -1 with the selected chains, or an exit status.
  int run(const char* command, std::optional<Dataset>& ds, std::vector<TileChain>& chains) {
    if (bbox.empty() && footprint.empty()) {
      std::fprintf(stderr, "r3dm-edit %s: give --bbox or --footprint\n", command);
      return exit_code::kUsage;
    }
    if (int rc = check_dataset(command, dataset); rc >= 0) return rc;
    auto d = Dataset::open(dataset);
    if (!d.ok()) return d.status().input() ? exit_code::kFailed : exit_code::kRuntime;
    Diagnostics diags;
    std::vector<PlanPolygon> area;
    if (!selection_area(bbox, footprint, crs, d->info, area, diags)) {
      std::fputs(rendered(diags).c_str(), stderr);
      return exit_code::kFailed;
    }
    chains = select_tiles(*d, area);
    ds = std::move(*d);
    return -1;
  }
};

}  // namespace

int select(int argc, char** argv) {
  CLI::App app{
      "List the finest tiles under an area, each with the file and transform node of every level "
      "from finest "
      "to root (the seed's Fig. 3.4 list, computed)."};
  app.name("r3dm-edit select");
  AreaArgs a;
  bool json = false;
  a.add(app);
  app.add_flag("--json", json, "machine-readable output");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  std::optional<Dataset> ds;
  std::vector<TileChain> chains;
  if (int rc = a.run("select", ds, chains); rc >= 0) return rc;
  std::fputs((json ? chains_json(chains) : chains_text(chains)).c_str(), stdout);
  return exit_code::kOk;
}

int extract(int argc, char** argv) {
  CLI::App app{
      "Merge the finest tiles under an area into one editable file (.osgt .osgb .flt .obj) in "
      "world-aligned "
      "coordinates around a stated origin, one group per tile; edit it, then use it as a 'patch' "
      "edit."};
  app.name("r3dm-edit extract");
  AreaArgs a;
  std::string out;
  a.add(app);
  app.add_option("--out", out, "the file to write")->required();
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  std::optional<Dataset> ds;
  std::vector<TileChain> chains;
  if (int rc = a.run("extract", ds, chains); rc >= 0) return rc;
  std::vector<TileKey> leaves;
  for (const TileChain& c : chains) leaves.push_back(c.leaf);
  auto r = r3dm::extract(*ds, leaves, out);
  if (!r.ok()) {
    std::fprintf(stderr, "r3dm-edit extract: error: %s\n", r.status().message().c_str());
    return r.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  say("extract: %zu tile(s), %zu triangles to %s\norigin = [%.3f, %.3f, %.3f]   (file coordinates "
      "+ origin = dataset "
      "coordinates; give it to the patch edit as 'origin')\n",
      r->tiles, r->triangles, out.c_str(), r->origin[0], r->origin[1], r->origin[2]);
  return exit_code::kOk;
}

}  // namespace r3dm::cli

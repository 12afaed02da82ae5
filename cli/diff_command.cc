// diff: what changed between two manifests (files or git REV:path specs), for review.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "compiler/diff/diff_html.h"
#include "compiler/diff/diff_report.h"
#include "compiler/diff/git_input.h"
#include "compiler/diff/manifest_diff.h"
#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/diff_pictures.h"
#include "runtime/exec/preview.h"
#include "runtime/safe_write.h"

namespace r3dm::cli {

namespace fs = std::filesystem;

namespace {

// One side: a file as given, or a git spec materialized into its own temporary folder.
struct Input {
  std::string spec;
  std::unique_ptr<TempFolder> temp;
  ManifestSide side;
};

int open_input(const std::string& spec, Input& in) {
  in.spec = spec;
  in.side = {spec, spec};
  if (!is_git_spec(spec)) return -1;
  in.temp = std::make_unique<TempFolder>();
  if (!in.temp->ok()) {
    std::fprintf(stderr, "r3dm-edit diff: cannot make a temporary folder\n");
    return exit_code::kRuntime;
  }
  auto path = materialize_git_manifest(spec, in.temp->path());
  if (!path.ok()) {
    std::fprintf(stderr, "r3dm-edit diff: error: %s\n", path.status().message().c_str());
    return path.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  in.side.path = *path;
  return -1;
}

// Diagnostics name git inputs by their spec, not by the temporary copy.
std::string relabel(std::string text, const Input& in) {
  if (!in.temp) return text;
  const std::string from = in.side.path;
  for (size_t at = 0; (at = text.find(from, at)) != std::string::npos;) {
    text.replace(at, from.size(), in.spec);
    at += in.spec.size();
  }
  return text;
}

// Plans one side against the dataset, printing its diagnostics by the side's label.
int plan_side(const Input& in, const std::string& dataset, std::optional<Plan>& plan) {
  Diagnostics d, loaded;  // (the manifest's own warnings: diff_manifests printed them already)
  Manifest m;
  if (load_manifest(in.side.path, ValidateOptions{}, loaded, m))
    plan = resolve(m, dataset, d);
  else
    d.append(loaded);
  std::fputs(relabel(rendered(d), in).c_str(), stderr);
  return plan ? -1 : exit_code::kFailed;
}

// The effect of every added, removed, changed or reordered edit on the dataset (both versions
// planned, only their finest tiles executed, in memory).
int effects_of(const ManifestDiff& d, const Input& a, const Input& b, const std::string& dataset,
               std::map<std::string, EditEffect>& out, exec::Preview* preview,
               const std::string& images, std::optional<Plan>& new_plan) {
  if (int rc = check_dataset("diff", dataset); rc >= 0) return rc;
  std::optional<Plan> pa;
  if (int rc = plan_side(a, dataset, pa); rc >= 0) return rc;
  if (int rc = plan_side(b, dataset, new_plan); rc >= 0) return rc;
  std::vector<std::string> ids;
  for (const EditDiff& e : d.edits)
    if (e.status != EditStatus::kUnchanged) ids.push_back(e.id);  // (reordered: its effect too)
  auto effects = exec::edit_effects(*pa, *new_plan, ids, preview, kPictureMargin);
  if (!effects.ok()) {
    std::fprintf(stderr, "r3dm-edit diff: error: %s\n", effects.status().message().c_str());
    return effects.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  out = std::move(*effects);
  if (!preview) return -1;
  // The pictures: one colour range for every before and after picture of the review.
  const std::array<double, 2> zrange{new_plan->info.extent.min[2], new_plan->info.extent.max[2]};
  for (const EditDiff& e : d.edits) {
    if (e.status != EditStatus::kAdded && e.status != EditStatus::kChanged &&
        e.status != EditStatus::kReordered)
      continue;
    auto pics = write_edit_pictures(*preview, *pa, *new_plan, e.id, images, zrange);
    if (!pics.ok()) {
      std::fprintf(stderr, "r3dm-edit diff: error: %s\n", pics.status().message().c_str());
      return pics.status().input() ? exit_code::kFailed : exit_code::kRuntime;
    }
    detail("diff: %s/%s, %s, %s (dz +-%g m)\n", images.c_str(), pics->before.c_str(),
           pics->after.c_str(), pics->dz.c_str(), pics->dz_range);
  }
  return -1;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The pictures of every added or changed edit, read back for the html page.
std::map<std::string, EditImages> embedded(const ManifestDiff& d, const std::string& dir) {
  std::map<std::string, EditImages> out;
  for (const EditDiff& e : d.edits)
    if (e.status == EditStatus::kAdded || e.status == EditStatus::kChanged)
      out[e.id] = {slurp(dir + "/" + e.id + "-before.png"), slurp(dir + "/" + e.id + "-after.png"),
                   slurp(dir + "/" + e.id + "-dz.png")};
  return out;
}

}  // namespace

int diff(int argc, char** argv) {
  CLI::App app{
      "What changed between two manifests, edit by edit: added, removed, changed (every key old -> "
      "new, footprint area and displacement, input files by content), reordered. OLD and NEW are "
      "manifest files or git revisions REV:path (inputs read at the same revision)."};
  app.name("r3dm-edit diff");
  std::string old_spec, new_spec, format = "text", out, images, dataset;
  bool exit_code_flag = false;
  app.add_option("OLD", old_spec,
                 "the manifest before: a file or REV:path (e.g. HEAD~1:edits/city.toml)")
      ->required();
  app.add_option("NEW", new_spec, "the manifest after: a file or REV:path")->required();
  app.add_option("--format", format,
                 "text (like terraform plan), json (docs/diff-format.md), markdown, html (one "
                 "self-contained page "
                 "with a before/after slider per edit; needs --dataset)")
      ->check(CLI::IsMember({"text", "json", "markdown", "html"}));
  app.add_option(
      "--dataset", dataset,
      "also the effect on this dataset: resolved parameters, tiles and files per level, and on the "
      "finest level area, cut and fill, largest |dz| (both versions planned, only their tiles "
      "computed)");
  app.add_option("--images", images,
                 "with --dataset: write <id>-before.png, <id>-after.png, <id>-dz.png (world files, "
                 ".prj) of every "
                 "added or changed edit into this folder, and link them from the report");
  app.add_option("--out", out, "write the report to this file instead of stdout");
  app.add_flag("--exit-code", exit_code_flag,
               "exit 1 when anything differs (as git diff --exit-code)");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (format == "html" && dataset.empty()) {
    std::fprintf(
        stderr,
        "r3dm-edit diff: --format html needs --dataset (its pictures are of the dataset)\n");
    return exit_code::kUsage;
  }
  // html embeds the pictures: without --images they are drawn into a private temporary folder.
  std::unique_ptr<TempFolder> picture_temp;
  const bool html = format == "html";
  if (html && images.empty()) {
    picture_temp = std::make_unique<TempFolder>();
    if (!picture_temp->ok()) {
      std::fprintf(stderr, "r3dm-edit diff: cannot make a temporary folder\n");
      return exit_code::kRuntime;
    }
    images = (picture_temp->path() / "images").string();
  }
  if (!images.empty() && dataset.empty()) {
    std::fprintf(stderr,
                 "r3dm-edit diff: --images needs --dataset (the pictures are of the dataset)\n");
    return exit_code::kUsage;
  }
  Input a, b;
  if (int rc = open_input(old_spec, a); rc >= 0) return rc;
  if (int rc = open_input(new_spec, b); rc >= 0) return rc;
  Diagnostics diags;
  ManifestDiff d;
  const bool ok = diff_manifests(a.side, b.side, diags, d);
  std::fputs(relabel(relabel(rendered(diags), a), b).c_str(), stderr);
  if (!ok) {
    std::fprintf(stderr, "r3dm-edit diff: fix the errors above first\n");
    return exit_code::kFailed;
  }
  ReportOptions ro;
  // Links from the report to its pictures: relative to the report's own folder when it is a file.
  ro.images = picture_temp ? "" : images;
  if (!ro.images.empty() && !out.empty())
    ro.images = fs::absolute(images)
                    .lexically_normal()
                    .lexically_relative(fs::absolute(out).parent_path().lexically_normal())
                    .generic_string();
  std::map<std::string, EditEffect> effects;
  std::optional<Plan> new_plan;
  if (!dataset.empty()) {
    exec::Preview preview;
    if (int rc = effects_of(d, a, b, dataset, effects, images.empty() ? nullptr : &preview, images,
                            new_plan);
        rc >= 0)
      return rc;
    ro.effects = &effects;
  }
  const std::string text = html                   ? diff_html(d, ro, embedded(d, images))
                           : format == "json"     ? diff_json(d, ro)
                           : format == "markdown" ? diff_markdown(d, ro)
                                                  : diff_text(d, ro);
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
  } else if (Status s = write_file_atomic(out, text); !s.ok()) {
    std::fprintf(stderr, "r3dm-edit diff: %s\n", s.message().c_str());
    return exit_code::kRuntime;
  }
  return exit_code_flag && !d.empty() ? exit_code::kFailed : exit_code::kOk;
}

}  // namespace r3dm::cli

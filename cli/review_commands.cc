// plan --out and build --plan: plan, review, apply. The reviewed plan records the content hash
// of every input (runtime/exec/plan_inputs.h); build refuses it when any differs now.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "compiler/diff/manifest_diff.h"
#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/bounded_read.h"
#include "runtime/exec/plan_inputs.h"
#include "runtime/safe_write.h"

namespace r3dm::cli {

namespace fs = std::filesystem;

namespace {

// Loads, validates and resolves like plan, then hashes every input the plan is made from.
int resolve_with_inputs(const char* command, const std::string& file, const std::string& dataset,
                        bool outside, std::optional<Plan>& plan, exec::PlanInputs& inputs) {
  SyntaxTree tree;
  std::string ds;
  if (int rc = load_and_resolve(command, file, dataset, outside, plan, &tree, &ds); rc >= 0)
    return rc;
  inputs = exec::plan_inputs(*plan, manifest_input_files(tree), ds);
  return -1;
}

// The reviewed plan file: a regular file (a FIFO is refused, not waited on), at most 1 GiB.
Result<std::string> read_plan_file(const std::string& path) {
  auto text = read_file_bounded(path, uint64_t(1) << 30);
  if (!text.ok() && text.status().input())
    return Status::input_error(text.status().message() + " (a reviewed plan from 'plan --out')");
  return text;
}

// The reviewed plan names the manifest and the dataset relative to its own folder, so that it
// applies from any working folder (and in a checkout elsewhere).
std::string relative_to(const std::string& path, const fs::path& dir) {
  if (path.empty()) return path;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec).lexically_normal();
  const fs::path base = fs::absolute(dir.empty() ? fs::path(".") : dir, ec).lexically_normal();
  const fs::path rel = abs.lexically_relative(base);
  return rel.empty() ? abs.string() : rel.generic_string();
}

std::string resolved_from(const std::string& path, const fs::path& dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (dir / path).lexically_normal().string();
}

}  // namespace

int write_reviewed_plan(const std::string& file, const std::string& dataset, bool outside,
                        const std::string& out) {
  std::optional<Plan> p;
  exec::PlanInputs in;
  if (int rc = resolve_with_inputs("plan", file, dataset, outside, p, in); rc >= 0) return rc;
  const fs::path dir = fs::path(out).parent_path();
  // (As --images does: "--out review/plan.json" in a fresh clone makes review/.)
  if (std::error_code ec;
      !dir.empty() && !fs::is_directory(dir) && !fs::create_directories(dir, ec) && ec) {
    std::fprintf(stderr, "r3dm-edit plan: cannot make %s: %s\n", dir.string().c_str(),
                 ec.message().c_str());
    return exit_code::kRuntime;
  }
  in.manifest = relative_to(in.manifest, dir);
  in.dataset = relative_to(in.dataset, dir);
  if (Status s = write_file_atomic(out, exec::reviewed_plan_json(in, *p)); !s.ok()) {
    std::fprintf(stderr, "r3dm-edit plan: %s\n", s.message().c_str());
    return exit_code::kRuntime;
  }
  say("plan: %zu edit(s), %zu file(s); %zu input file(s) and %zu source file(s) hashed into %s\n",
      p->edits.size(), p->files.size(), in.files.size(), in.source.size(), out.c_str());
  return exit_code::kOk;
}

int load_reviewed_plan(const std::string& plan_file, std::string file, std::string dataset,
                       bool outside, std::optional<Plan>& plan) {
  auto text = read_plan_file(plan_file);
  if (!text.ok()) {
    std::fprintf(stderr, "r3dm-edit build: error: %s\n", text.status().message().c_str());
    return text.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  auto reviewed = exec::read_reviewed_plan(*text, plan_file);
  if (!reviewed.ok()) {
    std::fprintf(stderr, "r3dm-edit build: error: %s\n", reviewed.status().message().c_str());
    return exit_code::kFailed;
  }
  const fs::path dir = fs::path(plan_file).parent_path();
  if (file.empty()) file = resolved_from(reviewed->manifest, dir);
  if (dataset.empty()) dataset = resolved_from(reviewed->dataset, dir);
  exec::PlanInputs now;
  if (int rc = resolve_with_inputs("build", file, dataset, outside, plan, now); rc >= 0) return rc;
  const std::vector<std::string> changed = exec::changed_inputs(*reviewed, now);
  if (changed.empty() && !exec::body_matches(*text, *reviewed, now, *plan)) {
    std::fprintf(stderr,
                 "r3dm-edit build: error: %s: its plan is not the one its hashes stand for (the "
                 "file was edited after 'r3dm-edit plan' wrote it); write it again: r3dm-edit "
                 "plan %s --dataset %s --out %s\n",
                 plan_file.c_str(), file.c_str(), dataset.c_str(), plan_file.c_str());
    return exit_code::kFailed;
  }
  if (changed.empty()) {
    detail("build: %s applies as reviewed (plan %s)\n", plan_file.c_str(), now.plan_sha256.c_str());
    return -1;
  }
  std::fprintf(stderr,
               "r3dm-edit build: error: %s is not what would be built now; %zu input(s) differ:\n",
               plan_file.c_str(), changed.size());
  for (const std::string& c : changed) std::fprintf(stderr, "  %s\n", c.c_str());
  std::fprintf(stderr,
               "review the change and write the plan again: r3dm-edit plan %s --dataset %s --out "
               "%s\n",
               file.c_str(), dataset.c_str(), plan_file.c_str());
  return exit_code::kFailed;
}

}  // namespace r3dm::cli

#include "runtime/executor.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <set>

#include "runtime/exec/executor_state.h"
#include "runtime/exec/explain.h"
#include "runtime/exec/hash_cache.h"
#include "runtime/exec/incremental.h"
#include "runtime/exec/prepare.h"
#include "runtime/exec/shards.h"
#include "runtime/fsutil.h"
#include "runtime/lock_file.h"
#include "runtime/output_dir.h"
#include "runtime/parallel.h"
#include "runtime/root_file.h"
#include "runtime/safe_write.h"
#include "runtime/source_tree.h"

// The order of a build: prepare the edits, the finest level (exec/leaves.cc), untouched files
// linked, then the output files level by level, finest first (exec/file_job.cc), in parallel
// within a level and merged in plan order; then dataset.xml, the lock file, and the publish.
namespace r3dm {

namespace fs = std::filesystem;

namespace {

// One file level: its jobs in parallel, their results merged in plan order (deterministic).
struct Levels {
  exec::Executor& x;
  BuildSummary& sum;
  LinkCounts& links;
  LockHashes& hashes;
  const std::map<std::string, exec::FileInputs>& inputs;
  std::map<std::string, exec::FileRecord>& records;
  const fs::path& out;  // where the staging folder is published
  double zlo, zhi;      // world z range of everything written so far
  size_t done;

  std::vector<exec::FileResult> run_jobs(const std::vector<const PlanFile*>& jobs) {
    std::vector<exec::FileResult> results(jobs.size());
    std::mutex mu;
    parallel_for(jobs.size(), x.opt.jobs, [&](size_t i) {
      results[i] = x.file_job(*jobs[i]);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (x.opt.progress) x.opt.progress("build", done, x.plan.files.size());
      if (x.opt.after_file) x.opt.after_file(done);
    });
    return results;
  }

  // A file whose inputs did not change since the previous build at OUT: its bytes and its
  // recorded bounds, exactly as a rebuild would make them.
  Status keep_previous(const PlanFile& f, exec::FileResult& r) {
    const exec::FileRecord& rec = x.previous.files.at(f.path);
    for (const std::string& rel : {f.path, x.plan.info.descriptor_path(f.key)}) {
      auto from = x.inside_previous(rel);
      if (!from.ok()) return from.status();
      if (Status s = link_or_copy(*from, x.staging / rel, links); !s.ok()) return s;
    }
    r.kept = true;
    r.sha_in = rec.inputs.source, r.sha_desc_in = rec.inputs.descriptor;
    r.sha_out = rec.out, r.sha_desc_out = rec.descriptor_out;
    r.zlo = rec.zlo, r.zhi = rec.zhi;
    r.xy = rec.xy;
    r.boxes = rec.boxes;
    return {};
  }

  // A file whose transforms and descriptor did not change keeps the source's bytes (linked).
  Status keep_source(const PlanFile& f, exec::FileResult& r) {
    for (const std::string& rel : {f.path, x.plan.info.descriptor_path(f.key)}) {
      auto from = x.inside_source(rel);
      if (!from.ok()) return from.status();
      if (Status s = link_or_copy(*from, x.staging / rel, links); !s.ok()) return s;
    }
    r.sha_out = r.sha_in;
    r.sha_desc_out = r.sha_desc_in = x.inputs->at(f.path).descriptor;
    return {};
  }

  Status run(int level) {
    std::vector<const PlanFile*> all, jobs;
    for (const PlanFile& f : x.plan.files)
      if (f.key.level == level && !x.elsewhere.count(f.path))
        (x.kept.count(f.path) ? all : jobs).push_back(&f);
    std::vector<exec::FileResult> results = run_jobs(jobs);
    for (const PlanFile* f : all) {  // the kept ones, after the rebuilt ones: merged in plan order
      jobs.push_back(f);
      results.emplace_back();
      if (Status s = keep_previous(*f, results.back()); !s.ok()) return s;
    }
    std::vector<size_t> order(jobs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return jobs[a]->path < jobs[b]->path; });
    for (size_t i : order) {
      exec::FileResult& r = results[i];
      if (!r.status.ok()) return r.status;
      if (r.unchanged && !r.kept)
        if (Status s = keep_source(*jobs[i], r); !s.ok()) return s;
      for (const auto& [k, b] : r.boxes) x.child_boxes[k] = b;
      x.child_z[jobs[i]->key] = {r.zlo, r.zhi};
      x.child_xy[jobs[i]->key] = r.xy;
      for (const auto& [lv, n] : r.tiles) sum.tiles_per_level[lv] += n;
      sum.vertices_moved += r.moved;
      sum.triangles_added += r.added;
      zlo = std::min(zlo, r.zlo), zhi = std::max(zhi, r.zhi);
      hashes[jobs[i]->path] = {r.sha_in, r.sha_out};
      hashes[x.plan.info.descriptor_path(jobs[i]->key)] = {r.sha_desc_in, r.sha_desc_out};
      records[jobs[i]->path] = {
          inputs.at(jobs[i]->path), r.sha_out, r.sha_desc_out, r.zlo, r.zhi, r.xy, r.boxes};
      sum.files_kept += r.kept ? 1 : 0;
      if (!r.kept && !r.unchanged && x.hash_cache) {  // written here: known bytes, new inodes
        const std::string desc = x.plan.info.descriptor_path(jobs[i]->key);
        x.hash_cache->wrote(x.staging / jobs[i]->path, out / jobs[i]->path, r.sha_out);
        x.hash_cache->wrote(x.staging / desc, out / desc, r.sha_desc_out);
      }
    }
    return {};
  }
};

// The source and OUT, checked against each other and locked: the source read-locked (no build
// replaces it while this one reads it), OUT write-locked, in path order, so that two builds
// reading each other's output cannot deadlock.
struct Locked {
  fs::path src, out;  // the source's real path; OUT as the operating system resolves it
  std::unique_ptr<ReadLock> src_lock;
  std::unique_ptr<OutputDir> outdir;
};

Result<Locked> open_locked(const Plan& plan, const BuildOptions& opt) {
  std::error_code ec;
  Locked l;
  // The real source folder: every read and every link is checked to stay inside it.
  l.src = fs::canonical(plan.dataset, ec);
  if (ec)
    return Status::input_error(plan.dataset + ": cannot open the source dataset: " + ec.message());
  // OUT as the operating system resolves it: the checks look at the folder that is replaced.
  auto resolved = resolve_output_path(opt.out);
  if (!resolved.ok()) return resolved.status();
  l.out = *resolved;
  if (path_within(l.out, l.src))
    return Status::input_error(l.out.string() +
                               ": the output must not be inside the source "
                               "dataset " +
                               l.src.string());
  if (path_within(l.src, l.out))
    return Status::input_error(l.out.string() +
                               ": the output must not contain the source "
                               "dataset " +
                               l.src.string());
  OutputDirOptions dir_options;
  dir_options.wait = opt.wait;
  dir_options.note = opt.note;
  dir_options.protect = {l.src};
  Result<std::unique_ptr<ReadLock>> src_lock = Status::error("unlocked");
  if (l.src < l.out) src_lock = ReadLock::acquire(l.src, dir_options);
  auto outdir = OutputDir::open(l.out, dir_options);
  if (!outdir.ok()) return outdir.status();
  if (!(l.src < l.out)) src_lock = ReadLock::acquire(l.src, dir_options);
  if (!src_lock.ok()) return src_lock.status();
  l.src_lock = std::move(*src_lock);
  l.outdir = std::move(*outdir);
  if (fs::exists(l.out, ec) && !fs::exists(l.out / "r3dm-edit.lock", ec))
    return Status::input_error(
        l.out.string() +
        ": exists and is not an r3dm-edit build output (no r3dm-edit.lock); choose another --out");
  return l;
}

// Incremental and sharded builds: what the previous build at OUT made, and the plan files that
// other shards build.
void previous_and_shards(exec::Executor& x, const fs::path& out) {
  std::error_code ec;
  if (x.opt.clean) {
    x.previous.absent_because = "--clean";
  } else if (fs::exists(out, ec)) {
    x.previous_out = fs::canonical(out, ec);
    x.previous = exec::read_previous_build(out);
  } else {
    x.previous.absent_because = "no previous build";
  }
  if (x.opt.shard_count > 0)
    for (const auto& [path, s] : exec::assign_shards(x.plan, x.opt.shard_count))
      if (s != x.opt.shard_index) x.elsewhere.insert(path);
}

// What a build writes into staging besides the rewritten files, and their records.
struct Written {
  LinkCounts links;
  LockHashes hashes;  // path -> source and output SHA-256
  std::map<std::string, exec::FileRecord> records;
  double zlo = 0, zhi = 0;  // world z range of the edited dataset
};

// Untouched files as hard links into staging, then the rewritten files, finest file level
// first (a descriptor lists its children's new boxes).
Status write_files(exec::Executor& x, const std::map<std::string, exec::FileInputs>& inputs,
                   const fs::path& out, BuildSummary& sum, Written& w) {
  const Plan& plan = x.plan;
  std::set<std::string> rewritten{"dataset.xml", kRootFileName, "r3dm-edit.lock",
                                  "r3dm-edit.explain.json"};
  for (const PlanFile& f : plan.files) {
    rewritten.insert(f.path);
    rewritten.insert(plan.info.descriptor_path(f.key));
  }
  if (Status s = link_untouched(x.src, x.staging, rewritten, w.links); !s.ok()) return s;
  Levels levels{x,
                sum,
                w.links,
                w.hashes,
                inputs,
                w.records,
                out,
                plan.info.extent.min[2],
                plan.info.extent.max[2],
                0};
  for (int L = plan.info.grid.leaf_level - 1; L >= plan.info.root_level; --L)
    if (Status s = levels.run(L); !s.ok()) return s;
  w.zlo = levels.zlo, w.zhi = levels.zhi;
  sum.files_rewritten = plan.files.size() - sum.files_kept - x.elsewhere.size();
  sum.files_linked = w.links.linked, sum.files_copied = w.links.copied;
  return {};
}

// dataset.xml with the new height range, the root file viewers open, the lock file and the
// explanation, all in staging.
Status write_metadata(const exec::Executor& x,
                      const std::map<std::string, exec::FileInputs>& inputs, const Written& w) {
  const Plan& plan = x.plan;
  DatasetInfo info = plan.info;
  info.extent.min[2] = w.zlo;
  info.extent.max[2] = w.zhi;
  if (Status s = write_dataset_info(x.staging / "dataset.xml", info); !s.ok()) return s;
  SubtreeExtents roots;
  for (const TileKey& k : info.roots)
    if (auto xy = x.child_xy.find(k); xy != x.child_xy.end())
      if (auto z = x.child_z.find(k); z != x.child_z.end())
        roots[k] = {xy->second[0], xy->second[1], z->second.first,
                    xy->second[2], xy->second[3], z->second.second};
  if (Status s = write_root_file(x.staging, info, roots); !s.ok()) return s;
  LockContents lock = lock_contents(plan, x.edit_texts, x.src, x.staging, w.hashes, w.records);
  if (x.opt.shard_count > 0) {
    lock.shard = LockShard{x.opt.shard_index, x.opt.shard_count, {}};
    for (const PlanFile& f : plan.files) lock.shard->plan_files.push_back(f.path);
  }
  if (Status s = write_file_atomic(x.staging / "r3dm-edit.lock", lock_json(lock)); !s.ok())
    return s;
  const std::string why = exec::explain_json(plan, inputs, x.previous, x.kept, x.elsewhere);
  return write_file_atomic(x.staging / "r3dm-edit.explain.json", why);
}

}  // namespace

Result<BuildSummary> build(const Plan& plan, const BuildOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto locked = open_locked(plan, opt);
  if (!locked.ok()) return locked.status();
  const fs::path& out = locked->out;
  BuildSummary sum;
  sum.recovered = locked->outdir->recovered();
  exec::Executor x(plan, opt, locked->src, locked->outdir->staging());
  exec::HashCache hash_cache(out);
  hash_cache.load(!opt.clean);  // --clean trusts nothing of earlier builds
  x.hash_cache = &hash_cache;
  previous_and_shards(x, out);
  if (Status s = x.check_source_files(); !s.ok()) return s;
  x.edit_texts = plan_edit_texts(plan);  // formatted once: hashed and recorded
  const auto inputs = exec::file_inputs(plan, x.edit_texts, x.src, &hash_cache);
  x.inputs = &inputs;
  exec::decide_reuse(x, inputs);
  if (Status s = exec::prepare_edits(x); !s.ok()) return s;
  if (Status s = x.leaves_phase(); !s.ok()) return s;
  Written w;
  if (Status s = write_files(x, inputs, out, sum, w); !s.ok()) return s;
  if (Status s = write_metadata(x, inputs, w); !s.ok()) return s;
  if (Status s = locked->outdir->publish(true); !s.ok()) return s;
  hash_cache.save();  // after the publish: the keys as the next build will see them
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace r3dm

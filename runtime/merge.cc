#include "runtime/merge.h"

#include <algorithm>
#include <map>
#include <set>

#include "runtime/bounded_read.h"
#include "runtime/dataset.h"
#include "runtime/explain_report.h"
#include "runtime/fsutil.h"
#include "runtime/json.h"
#include "runtime/json_read.h"
#include "runtime/lock_file.h"
#include "runtime/output_dir.h"
#include "runtime/root_file.h"
#include "runtime/safe_write.h"
#include "runtime/sha256.h"
#include "runtime/source_tree.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kBookkeeping = {"dataset.xml", "root.osgb", "r3dm-edit.lock",
                                            "r3dm-edit.explain.json"};

std::string descriptor_of(const std::string& tile_file) {
  return fs::path(tile_file).replace_extension(".xml").generic_string();
}

// The shards are one plan's, all of them, each file built once.
Status check_cover(const std::vector<fs::path>& shards, const std::vector<LockContents>& locks) {
  const LockShard* first = locks[0].shard ? &*locks[0].shard : nullptr;
  if (!first)
    return Status::input_error(shards[0].string() + ": not a shard (built without --shard)");
  std::set<int> seen;
  std::map<std::string, size_t> owner;
  for (size_t i = 0; i < locks.size(); ++i) {
    const std::string name = shards[i].string();
    if (!locks[i].shard) return Status::input_error(name + ": not a shard (built without --shard)");
    if (locks[i].plan_sha256 != locks[0].plan_sha256)
      return Status::input_error(name + ": built from another plan than " + shards[0].string() +
                                 " (plan " + locks[i].plan_sha256.substr(0, 12) + " vs " +
                                 locks[0].plan_sha256.substr(0, 12) + ")");
    if (locks[i].shard->count != first->count || locks[i].shard->plan_files != first->plan_files)
      return Status::input_error(name + ": a shard of another split (" +
                                 std::to_string(locks[i].shard->count) + " shards)");
    if (!seen.insert(locks[i].shard->index).second)
      return Status::input_error(name + ": shard " + std::to_string(locks[i].shard->index + 1) +
                                 " given twice");
    for (const auto& [path, r] : locks[i].records)
      if (!owner.emplace(path, i).second)
        return Status::input_error(path + ": built by two shards (" + shards[owner[path]].string() +
                                   ", " + name + ")");
  }
  for (int s = 0; s < first->count; ++s)
    if (!seen.count(s))
      return Status::input_error("shard " + std::to_string(s + 1) + "/" +
                                 std::to_string(first->count) + " is missing");
  for (const std::string& f : first->plan_files)
    if (!owner.count(f)) return Status::input_error(f + ": no shard built it");
  if (owner.size() != first->plan_files.size())
    return Status::input_error("the shards built files the plan does not have");
  return {};
}

// Where OUT may go: not a shard, not inside or around one, and not inside any dataset (the
// shards' untouched files are hard links into the source: a merge into a folder of the source
// would write into the user's data).
Status check_out(const fs::path& out, const std::vector<fs::path>& shards) {
  auto resolved = resolve_output_path(out);
  if (!resolved.ok()) return resolved.status();
  for (const fs::path& s : shards) {
    const fs::path real = fs::canonical(s);
    if (path_within(*resolved, real) || path_within(real, *resolved))
      return Status::input_error(out.string() + ": the output must not be a shard, inside one or " +
                                 "contain one (" + s.string() + ")");
  }
  std::error_code ec;
  for (fs::path p = resolved->parent_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / "dataset.xml", ec))
      return Status::input_error(out.string() + ": inside the dataset " + p.string() +
                                 "; the output must not be inside a dataset");
    if (p == p.root_path()) break;
  }
  return {};
}

// Each shard's own files and dataset.xml are the bytes its lock file recorded (a file changed
// or damaged since, on a shared file system, is not published).
Status check_hashes(const std::vector<fs::path>& shards, const std::vector<LockContents>& locks) {
  for (size_t i = 0; i < shards.size(); ++i) {
    auto same = [&](const std::string& rel, const std::string& sha) -> Status {
      std::error_code ec;
      const fs::path f = shards[i] / rel;
      if (!fs::is_regular_file(fs::symlink_status(f, ec)))
        return Status::input_error(f.string() + ": missing from its shard, or not a regular file");
      if (sha256_file(f) != sha)
        return Status::input_error(f.string() +
                                   ": changed since its shard was built (not the bytes its "
                                   "r3dm-edit.lock records)");
      return {};
    };
    if (Status s = same("dataset.xml", locks[i].dataset_out); !s.ok()) return s;
    if (locks[i].dataset_in != locks[0].dataset_in)
      return Status::input_error(shards[i].string() + ": built from another source than " +
                                 shards[0].string());
    for (const auto& [path, r] : locks[i].records) {
      if (Status s = same(path, r.out); !s.ok()) return s;
      if (Status s = same(descriptor_of(path), r.descriptor_out); !s.ok()) return s;
    }
  }
  return {};
}

// Every shard holds the same untouched files (the source's, hard links where it could): a file
// that one shard has and another lacks, or that differs, was put there or changed since.
Status check_untouched(const std::vector<fs::path>& shards, const std::vector<LockContents>& locks,
                       const std::set<std::string>& own, const fs::path& out) {
  std::vector<std::map<std::string, fs::path>> trees(shards.size());
  for (size_t i = 0; i < shards.size(); ++i) {
    const fs::path root = fs::canonical(shards[i]);
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_directory(ec)) continue;
      const std::string rel = it->path().lexically_relative(root).generic_string();
      if (!own.count(rel) && !kBookkeeping.count(rel)) trees[i][rel] = it->path();
    }
    if (ec) return Status::error(root.string() + ": cannot list: " + ec.message());
  }
  // OUT holding, where the parts rebuilt files, the very bytes they read is their source (an
  // earlier build's output used as the source): replacing it would remove the user's dataset. A
  // previous output of that source holds its own files there, and is replaced.
  size_t looked = 0, same = 0;
  for (const auto& [rel, h] : locks[0].files) {
    if (h.in.empty()) continue;
    std::error_code e;
    if (!fs::is_regular_file(out / rel, e)) break;
    same += sha256_file(out / rel) == h.in;
    if (++looked == 16) break;
  }
  if (looked > 0 && same == looked)
    return Status::input_error(out.string() +
                               ": the shards' source dataset (it holds the files they were made "
                               "from); choose another --out");
  for (size_t i = 1; i < shards.size(); ++i) {
    for (const auto& [rel, p] : trees[i])
      if (!trees[0].count(rel))
        return Status::input_error(p.string() + ": in this shard only (not the source's)");
    for (const auto& [rel, p] : trees[0]) {
      auto q = trees[i].find(rel);
      if (q == trees[i].end())
        return Status::input_error((shards[i] / rel).string() + ": missing from this shard");
      std::error_code e1, e2;
      if (fs::equivalent(p, q->second, e1) && !e1) continue;  // (one hard-linked file)
      if (fs::file_size(p, e1) != fs::file_size(q->second, e2) || e1 || e2 ||
          sha256_file(p) != sha256_file(q->second))
        return Status::input_error(q->second.string() + ": differs from " + p.string() +
                                   " (the shards' untouched files must be the source's)");
    }
  }
  return {};
}

// One source for all parts. Each part's records name the inputs of what their files were made
// from, other parts' files among them (a coarse file's children by their inputs hash, an edit's
// finest tiles by one hash): where the part that built such a file recorded other inputs, the
// parts were built from two versions of the source (a tile replaced between two shards' builds),
// which no single build makes. (Untouched files are compared by check_untouched.)
Status check_one_source(const std::vector<fs::path>& shards,
                        const std::vector<LockContents>& locks) {
  std::map<std::string, std::pair<std::string, size_t>> inputs_of;    // file -> (hash, part)
  std::map<std::string, std::pair<std::string, size_t>> propagation;  // edit id -> (hash, part)
  for (size_t i = 0; i < locks.size(); ++i)
    for (const auto& [path, r] : locks[i].records) inputs_of[path] = {r.inputs.hash, i};
  auto two = [&](size_t a, size_t b, const std::string& what) {
    return Status::input_error(shards[a].string() + " and " + shards[b].string() +
                               " were built from two versions of the source (" + what +
                               " differ): build every shard from one source");
  };
  for (size_t i = 0; i < locks.size(); ++i)
    for (const auto& [path, r] : locks[i].records) {
      for (const auto& [child, h] : r.inputs.children)
        if (auto it = inputs_of.find(child);
            it != inputs_of.end() && h.rfind("source:", 0) != 0 && it->second.first != h)
          return two(i, it->second.second, "the inputs of " + child);
      for (const auto& [edit, h] : r.inputs.propagation) {
        const auto [it, fresh] = propagation.try_emplace(edit, h, i);
        if (!fresh && it->second.first != h)
          return two(i, it->second.second, "the finest tiles under edit '" + edit + "'");
      }
    }
  return {};
}

// The union of the shards' explanations, in the layout explain_json writes; an error when one
// is missing or unreadable (the merged one would explain part of the build only).
Result<std::string> merged_explain(const std::vector<fs::path>& shards) {
  std::map<std::string, JsonValue> files;
  JsonValue dropped;
  for (const fs::path& s : shards) {
    auto text = read_file_bounded(s / "r3dm-edit.explain.json", uint64_t(1) << 30);
    auto v = text.ok() ? parse_json(*text) : Result<JsonValue>(text.status());
    if (!v.ok() || !v->is_object())
      return Status::input_error((s / "r3dm-edit.explain.json").string() +
                                 ": missing or unreadable (" +
                                 (v.ok() ? std::string("not an object") : v.status().message()) +
                                 "); build the shard again");
    for (const auto& [path, f] : (*v)["files"].members) files[path] = f;
    if (dropped.items.empty()) dropped = (*v)["dropped"];
  }
  JsonWriter j;
  j.begin_object().key("files").begin_object();
  for (const auto& [path, f] : files) explain_entry_json(j, path, f);
  j.end_object().key("dropped").begin_array();
  for (const JsonValue& d : dropped.items) j.value(d.str());
  j.end_array().end_object();
  return j.str() + "\n";
}

// Shard 0's tree (the untouched files and its own), then every other shard's own files.
Status stage_files(const std::vector<fs::path>& shards, const std::vector<LockContents>& locks,
                   const fs::path& staging) {
  LinkCounts counts;
  std::set<std::string> not_from_first(kBookkeeping);
  for (size_t i = 1; i < locks.size(); ++i)
    for (const auto& [path, r] : locks[i].records)
      not_from_first.insert(path), not_from_first.insert(descriptor_of(path));
  const fs::path first = fs::canonical(shards[0]);
  if (Status s = link_untouched(first, staging, not_from_first, counts); !s.ok()) return s;
  for (size_t i = 1; i < locks.size(); ++i) {
    const fs::path root = fs::canonical(shards[i]);
    for (const auto& [path, r] : locks[i].records)
      for (const std::string& rel : {path, descriptor_of(path)}) {
        std::error_code ec;
        const fs::path real = fs::canonical(root / rel, ec);
        if (ec || !path_within(real, root))
          return Status::input_error((root / rel).string() + ": missing from its shard");
        if (Status s = link_or_copy(real, staging / rel, counts); !s.ok()) return s;
      }
  }
  return {};
}

}  // namespace

Result<MergeSummary> merge_shards(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) return Status::input_error("no shards to merge");
  // Every part read-locked for the whole merge, as a build locks its source: a shard rebuilt
  // meanwhile waits (else its new files were linked beside the old ones' checked hashes: a mix).
  // In path order, OUT's lock with them, as builds take theirs: no two processes wait on each
  // other.
  std::vector<std::pair<fs::path, int>> order;  // (real path, part index or -1 for OUT)
  for (size_t i = 0; i < shards.size(); ++i) {
    std::error_code ec;
    const fs::path real = fs::canonical(shards[i], ec);
    if (ec) return Status::input_error(shards[i].string() + ": " + ec.message());
    order.push_back({real, int(i)});
  }
  auto resolved_out = resolve_output_path(out);
  if (!resolved_out.ok()) return resolved_out.status();
  order.push_back({*resolved_out, -1});
  std::sort(order.begin(), order.end());
  OutputDirOptions options;
  for (const fs::path& s : shards) options.protect.push_back(fs::canonical(s));
  std::vector<std::unique_ptr<ReadLock>> part_locks;
  std::unique_ptr<OutputDir> dir;
  for (const auto& [path, index] : order) {
    if (index < 0) {
      if (Status s = check_out(out, shards); !s.ok()) return s;
      auto d = OutputDir::open(out, options);
      if (!d.ok()) return d.status();
      dir = std::move(*d);
      continue;
    }
    auto l = ReadLock::acquire(path, options);
    if (!l.ok()) return l.status();
    part_locks.push_back(std::move(*l));
  }
  std::vector<LockContents> locks;
  for (const fs::path& s : shards) {
    auto l = read_lock(s / "r3dm-edit.lock");
    if (!l.ok()) return l.status();
    locks.push_back(std::move(*l));
  }
  if (Status s = check_cover(shards, locks); !s.ok()) return s;
  if (Status s = check_hashes(shards, locks); !s.ok()) return s;
  if (Status s = check_one_source(shards, locks); !s.ok()) return s;
  std::set<std::string> own;
  for (const LockContents& l : locks)
    for (const auto& [path, r] : l.records) own.insert(path), own.insert(descriptor_of(path));
  if (Status s = check_untouched(shards, locks, own, out); !s.ok()) return s;
  auto explain = merged_explain(shards);
  if (!explain.ok()) return explain.status();
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::exists(out / "r3dm-edit.lock", ec))
    return Status::input_error(
        out.string() +
        ": exists and is not an r3dm-edit build output (no r3dm-edit.lock); choose another --out");
  const fs::path staging = dir->staging();
  if (Status s = stage_files(shards, locks, staging); !s.ok()) return s;
  // dataset.xml: each shard's extent covers the source and its own files; together, all of them.
  auto info = read_dataset_info(shards[0] / "dataset.xml");
  if (!info.ok()) return info.status();
  for (size_t i = 1; i < shards.size(); ++i) {
    auto other = read_dataset_info(shards[i] / "dataset.xml");
    if (!other.ok()) return other.status();
    info->extent.min[2] = std::min(info->extent.min[2], other->extent.min[2]);
    info->extent.max[2] = std::max(info->extent.max[2], other->extent.max[2]);
  }
  if (Status s = write_dataset_info(staging / "dataset.xml", *info); !s.ok()) return s;
  LockContents merged = locks[0];
  merged.shard.reset();
  for (size_t i = 1; i < locks.size(); ++i) {
    for (const auto& [path, h] : locks[i].files) merged.files[path] = h;
    for (const auto& [path, r] : locks[i].records) merged.records[path] = r;
  }
  SubtreeExtents roots;  // as the single build takes them, from its records of the root files
  for (const TileKey& k : info->roots)
    if (auto r = merged.records.find(info->file_path(k)); r != merged.records.end())
      roots[k] = {r->second.xy[0], r->second.xy[1], r->second.zlo,
                  r->second.xy[2], r->second.xy[3], r->second.zhi};
  if (Status s = write_root_file(staging, *info, roots); !s.ok()) return s;
  merged.dataset_out = sha256_file(staging / "dataset.xml");
  if (Status s = write_file_atomic(staging / "r3dm-edit.lock", lock_json(merged)); !s.ok())
    return s;
  if (Status s = write_file_atomic(staging / "r3dm-edit.explain.json", *explain); !s.ok()) return s;
  if (Status s = dir->publish(true); !s.ok()) return s;
  return MergeSummary{shards.size(), merged.records.size()};
}

}  // namespace r3dm

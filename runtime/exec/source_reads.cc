#include "runtime/exec/executor_state.h"
#include "runtime/fsutil.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

Result<fs::path> Executor::inside_source(const std::string& rel) const {
  std::error_code ec;
  const fs::path real = fs::canonical(src / rel, ec);
  if (ec)
    return Status::input_error((src / rel).string() + ": missing from the source dataset (" +
                               ec.message() + ")");
  if (!real_path_within(real, src))  // (src is the source's real path)
    return Status::input_error((src / rel).string() + ": a symbolic link to " + real.string() +
                               ", outside the source dataset");
  return real;
}

Status Executor::check_source_files() const {
  auto check = [&](const std::string& rel, uint64_t limit) -> Status {
    auto p = inside_source(rel);
    if (!p.ok()) return p.status();
    std::error_code ec;
    const fs::file_status st = fs::status(*p, ec);
    if (fs::is_directory(st)) return Status::input_error((src / rel).string() + ": is a directory");
    if (!fs::is_regular_file(st))
      return Status::input_error((src / rel).string() + ": not a regular file");
    if (fs::file_size(*p, ec) > limit)
      return Status::input_error((src / rel).string() + ": larger than " + std::to_string(limit) +
                                 " bytes");
    return {};
  };
  if (Status s = check("dataset.xml", uint64_t(64) << 20); !s.ok()) return s;
  for (const PlanFile& f : plan.files) {
    if (Status s = check(f.path, kMaxTileFileBytes); !s.ok()) return s;
    if (Status s = check(plan.info.descriptor_path(f.key), uint64_t(64) << 20); !s.ok()) return s;
  }
  return {};
}

Result<fs::path> Executor::inside_previous(const std::string& rel) const {
  std::error_code ec;
  const fs::path real = fs::canonical(previous_out / rel, ec);
  if (ec || !real_path_within(real, previous_out) || !fs::is_regular_file(real, ec))
    return Status::input_error((previous_out / rel).string() +
                               ": not a regular file inside the previous build");
  return real;
}

Result<osg::ref_ptr<osg::Node>> Executor::read_source_node(const std::string& rel) const {
  auto p = inside_source(rel);
  if (!p.ok()) return p.status();
  return read_node(*p);
}

Result<TileDescriptor> Executor::read_source_descriptor(const std::string& rel) const {
  auto p = inside_source(rel);
  if (!p.ok()) return p.status();
  auto d = read_descriptor(*p);
  if (!d.ok())
    return Status::input_error(d.status().message() + " (the descriptor of a tile the plan edits)");
  return d;
}

}  // namespace r3dm::exec

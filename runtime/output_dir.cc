#include "runtime/output_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "runtime/fsutil.h"
#include "runtime/safe_write.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = ".r3dm-staging";

std::string unique_id() {
  std::random_device rd;
  char b[32];
  std::snprintf(b, sizeof b, "%d-%08x", int(::getpid()), unsigned(rd()));
  return b;
}

bool has_marker(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kMarker, ec) && !fs::is_symlink(dir, ec);
}

// ".<name>.r3dm-<kind>-<pid>-<8 hex digits>": exactly the names unique_id() makes, so that the
// folders of an OUT called "a.r3dm-staging-x" are never taken for those of an OUT called "a".
bool our_name(const std::string& n, const std::string& out_name, const char* kind) {
  const std::string prefix = "." + out_name + ".r3dm-" + kind + "-";
  if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string id = n.substr(prefix.size());
  const size_t dash = id.find('-');
  if (dash == std::string::npos || dash == 0 || id.size() - dash - 1 != 8) return false;
  for (size_t i = 0; i < id.size(); ++i)
    if (i != dash && !(std::isdigit(static_cast<unsigned char>(id[i])) ||
                       (i > dash && std::isxdigit(static_cast<unsigned char>(id[i])))))
      return false;
  return true;
}

// Reads "key value" lines: the value is the rest of the line (a folder name may hold spaces).
std::string journal_value(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.size() > key.size() && line.compare(0, key.size(), key) == 0 &&
        line[key.size()] == ' ')
      return line.substr(key.size() + 1);
  return "";
}

}  // namespace

Result<fs::path> resolve_output_path(const fs::path& out) {
  if (out.empty()) return Status::input_error("the output folder is empty");
  fs::path abs = fs::absolute(out);
  while (!abs.has_filename() && abs.has_relative_path())
    abs = abs.parent_path();  // "out/" -> "out"
  const fs::path name = abs.filename();
  if (name.empty() || name == "." || name == "..")
    return Status::input_error(out.string() + ": name the output folder itself, not '.' or '..'");
  std::error_code ec;
  const fs::path parent = fs::weakly_canonical(abs.parent_path(), ec);
  if (ec) return Status::error(abs.parent_path().string() + ": " + ec.message());
  return parent / name;
}

// The lock file beside a dataset folder.
fs::path lock_path(const fs::path& dir) {
  return dir.parent_path() / ("." + dir.filename().string() + ".r3dm-lock");
}

// Who holds `fd`'s lock, from the pid it wrote.
std::string holder_of(int fd) {
  char pid[32] = {0};
  [[maybe_unused]] ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
  std::string holder(pid);
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
  return "another r3dm-edit (pid " + (holder.empty() ? std::string("?") : holder) + ")";
}

Result<std::unique_ptr<ReadLock>> ReadLock::acquire(const fs::path& dataset,
                                                    const OutputDirOptions& opt) {
  std::unique_ptr<ReadLock> l(new ReadLock);
  const fs::path lock = lock_path(dataset);
  l->fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (l->fd_ < 0) {
    if (errno == EACCES || errno == EROFS || errno == EPERM)
      return l;  // read-only: nobody replaces it
    return Status::error(lock.string() +
                         ": cannot open the dataset's lock: " + std::strerror(errno));
  }
  if (::flock(l->fd_, LOCK_SH | LOCK_NB) == 0) return l;
  const std::string who = holder_of(l->fd_);
  if (!opt.wait)
    return Status::error(dataset.string() + ": " + who + " is building it now (lock " +
                         lock.string() + ")");
  if (opt.note)
    opt.note("waiting for " + who + " to finish building " + dataset.string() +
             ", which this build reads");
  while (::flock(l->fd_, LOCK_SH) != 0)
    if (errno != EINTR)
      return Status::error(lock.string() + ": cannot lock: " + std::strerror(errno));
  return l;
}

ReadLock::~ReadLock() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::unique_ptr<OutputDir>> OutputDir::open(const fs::path& out,
                                                   const OutputDirOptions& opt) {
  std::unique_ptr<OutputDir> d(new OutputDir);
  auto resolved = resolve_output_path(out);
  if (!resolved.ok()) return resolved.status();
  d->out_ = *resolved;
  d->parent_ = d->out_.parent_path();
  d->name_ = d->out_.filename().string();
  if (d->name_.find_first_of("\n\r") != std::string::npos)  // (the journal is one name a line)
    return Status::input_error(d->out_.string() + ": an output folder's name has no line breaks");
  std::error_code sec;
  if (fs::is_symlink(d->out_, sec))
    return Status::input_error(d->out_.string() +
                               ": is a symbolic link; give the folder itself (r3dm-edit replaces "
                               "OUT, never what a link points to)");
  d->journal_ = d->parent_ / ("." + d->name_ + ".r3dm-journal");
  d->protect_ = opt.protect;
  std::error_code ec;
  if (!fs::is_directory(d->parent_, ec)) fs::create_directories(d->parent_, ec);
  if (ec) return Status::error(d->parent_.string() + ": cannot create: " + ec.message());
  const fs::path lock = lock_path(d->out_);
  d->lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (d->lock_fd_ < 0)
    return Status::error(lock.string() + ": cannot open the build lock: " + std::strerror(errno));
  if (::flock(d->lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string who = holder_of(d->lock_fd_);
    if (!opt.wait)
      return Status::error(d->out_.string() + ": " + who + " is building it now (lock " +
                           lock.string() + ")");
    if (opt.note) opt.note("waiting for " + who + " to finish building " + d->out_.string());
    while (::flock(d->lock_fd_, LOCK_EX) != 0)
      if (errno != EINTR)
        return Status::error(lock.string() + ": cannot lock: " + std::strerror(errno));
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(d->lock_fd_, 0) != 0 ||
      ::pwrite(d->lock_fd_, me.data(), me.size(), 0) != ssize_t(me.size())) {
    // Only informative (who holds the lock); the flock itself is what excludes.
  }
  if (Status s = d->recover(); !s.ok()) return s;
  // Stale staging folders of ours (a build killed before its publish).
  for (auto it = fs::directory_iterator(d->parent_, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string n = it->path().filename().string();
    // A journal's temporary file: a kill came before its rename (the journal never existed).
    if (n.rfind("." + d->name_ + ".r3dm-journal.r3dm-tmp-", 0) == 0 &&
        fs::is_regular_file(it->symlink_status(ec))) {
      fs::remove(it->path(), ec);
      continue;
    }
    if (!our_name(n, d->name_, "staging") || fs::is_symlink(it->path(), ec)) continue;
    std::error_code empty_ec;
    if (fs::is_directory(it->path(), ec) && fs::is_empty(it->path(), empty_ec)) {
      fs::remove(
          it->path(),
          ec);  // killed between creating it and marking it: rmdir only removes an empty folder
    } else if (has_marker(it->path())) {
      if (Status s = d->remove_ours(it->path()); !s.ok()) return s;
      d->recovered_.push_back("removed the staging folder of an interrupted build (" + n + ")");
    }
  }
  const fs::path staging = d->parent_ / ("." + d->name_ + ".r3dm-staging-" + unique_id());
  if (!fs::create_directory(staging, ec) || ec)
    return Status::error(staging.string() +
                         ": cannot create the staging folder: " + (ec ? ec.message() : "exists"));
  d->staging_ =
      staging;  // created new by us: from here on the destructor removes it unless published
  // The marker is created in place (O_EXCL, in a folder made new just now): a kill at any moment
  // leaves an empty folder or one with the marker, both recognisably ours.
  const int mfd =
      ::open((staging / kMarker).c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (mfd < 0) return Status::error(write_error(errno, staging / kMarker));
  ::close(mfd);
  return d;
}

OutputDir::~OutputDir() {
  // This process created staging_ (a fresh name): it is ours whether or not the marker got there.
  if (!published_ && !staging_.empty() && !fs::is_symlink(staging_)) remove_ours(staging_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

Status OutputDir::remove_ours(const fs::path& dir) {
  for (const fs::path& p : protect_)
    if (path_within(p, dir))
      return Status::error(dir.string() + ": not removed: it holds " + p.string());
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec) return Status::error(dir.string() + ": cannot remove: " + ec.message());
  return {};
}

// The journal names the staging folder S that replaces OUT and the backup B of the previous OUT.
// OUT present: the publish finished (or never moved anything): B and an unpublished S go.
// OUT absent: S complete -> it becomes OUT; else B is restored.
Status OutputDir::recover() {
  std::error_code ec;
  const fs::file_status js = fs::symlink_status(journal_, ec);
  if (!fs::exists(js)) return {};
  if (!fs::is_regular_file(js))
    return Status::error(
        journal_.string() +
        ": not a journal r3dm-edit wrote (not a regular file); remove it if nothing else owns it");
  std::string text;
  {
    std::ifstream in(journal_);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const std::string sname = journal_value(text, "staging"), bname = journal_value(text, "old");
  auto real_dir = [&](const fs::path& p) {
    return !p.empty() && fs::is_directory(fs::symlink_status(p, ec));
  };
  // Only what is provably ours: S carries the marker; B was an output (its lock file, its
  // dataset.xml).
  const bool out_there = fs::exists(fs::symlink_status(out_, ec));
  // (S without the marker, beside OUT, is the previous OUT a swap put under S's name.)
  const bool swapped_old = out_there && fs::exists(parent_ / sname / "r3dm-edit.lock", ec);
  const fs::path S = our_name(sname, name_, "staging") && real_dir(parent_ / sname) &&
                             (has_marker(parent_ / sname) || swapped_old)
                         ? parent_ / sname
                         : fs::path();
  const fs::path B = our_name(bname, name_, "old") && real_dir(parent_ / bname) &&
                             fs::exists(parent_ / bname / "r3dm-edit.lock", ec) &&
                             fs::exists(parent_ / bname / "dataset.xml", ec)
                         ? parent_ / bname
                         : fs::path();
  if (!out_there && !S.empty() && fs::exists(S / "r3dm-edit.lock", ec) &&
      fs::exists(S / "dataset.xml", ec)) {
    if (Status s = rename_path(S, out_); !s.ok()) return s;
    recovered_.push_back("completed an interrupted publish: " + out_.string() +
                         " is the new build it was publishing");
  } else if (!out_there && !B.empty()) {
    if (Status s = rename_path(B, out_); !s.ok()) return s;
    recovered_.push_back("restored the previous " + out_.string() +
                         " that an interrupted publish had moved aside");
  }
  fs::remove(out_ / kMarker, ec);  // a publish interrupted right after its rename
  if (!B.empty() && fs::exists(B, ec)) {
    if (Status s = remove_ours(B); !s.ok()) return s;
    recovered_.push_back("removed the previous output an interrupted publish had left beside " +
                         out_.string());
  }
  if (!S.empty() && fs::exists(S, ec)) {
    const bool was_out = !has_marker(S);  // (else an unpublished build, removed as ever)
    if (Status s = remove_ours(S); !s.ok()) return s;
    recovered_.push_back(was_out ? "removed the previous output an interrupted publish had "
                                   "swapped out of " +
                                       out_.string()
                                 : "removed the staging folder of an interrupted build (" +
                                       S.filename().string() + ")");
  }
  if (Status s = fsync_dir(parent_); !s.ok()) return s;
  fs::remove(journal_, ec);
  return {};
}

Status OutputDir::publish(bool replace) {
  Status s = publish_steps(replace);
  // Failed once the journal was written: it says what to undo (the previous OUT back, ours gone).
  if (!s.ok() && fs::exists(journal_)) recover();
  return s;
}

Status OutputDir::publish_steps(bool replace) {
  std::error_code ec;
  const bool exists = fs::exists(out_, ec) || fs::is_symlink(out_, ec);
  if (exists && !replace)
    return Status::error(out_.string() + ": already exists; remove it or choose another --out");
  if (exists && (fs::is_symlink(out_, ec) || !fs::is_directory(out_, ec)))
    return Status::error(out_.string() + ": exists and is not a folder; not replaced");
  if (Status s = fsync_dir(staging_); !s.ok()) return s;
  const fs::path old = parent_ / ("." + name_ + ".r3dm-old-" + unique_id());
  const std::string journal =
      "staging " + staging_.filename().string() + "\nold " + old.filename().string() + "\n";
  if (Status s = write_file_atomic(journal_, journal); !s.ok()) return s;
  if (Status s = fsync_dir(parent_); !s.ok()) return s;
  // One swap where the file system can: OUT is never absent, not even for a reader between
  // two renames. The previous OUT is then under the staging name, without the marker; else it
  // is renamed to `old` first.
  bool swapped = false;
  if (exists)
    if (Status s = exchange_paths(staging_, out_, &swapped); !s.ok()) return s;
  if (exists && !swapped)
    if (Status s = rename_path(out_, old); !s.ok()) return s;
  if (!swapped)
    if (Status s = rename_path(staging_, out_); !s.ok()) return s;
  published_ = true;
  fs::remove(out_ / kMarker, ec);  // (a crash before this line: the next recovery removes it)
  if (Status s = fsync_dir(parent_); !s.ok()) return s;
  if (exists) fs::remove_all(swapped ? staging_ : old, ec);
  fs::remove(journal_, ec);
  return {};
}

}  // namespace r3dm

#include "compiler/diff/git_input.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "runtime/safe_write.h"

extern char** environ;

namespace r3dm {

namespace fs = std::filesystem;

bool is_git_spec(const std::string& spec) {
  std::error_code ec;
  if (fs::exists(spec, ec)) return false;
  const size_t colon = spec.find(':');
  return colon != std::string::npos && colon > 0 && colon + 1 < spec.size();
}

TempFolder::TempFolder() {
  const char* t = std::getenv("TMPDIR");
  std::string tmpl = std::string(t && *t ? t : "/tmp") + "/r3dm-diff-XXXXXX";
  if (mkdtemp(tmpl.data())) path_ = tmpl;  // mkdtemp makes it 0700: private to this user
}

TempFolder::~TempFolder() {
  std::error_code ec;
  if (!path_.empty()) fs::remove_all(path_, ec);
}

namespace {

// Reads both pipes to their end (stdout bounded by `limit`), so git never blocks on a full pipe.
bool drain(int out_fd, int err_fd, size_t limit, std::string& out, std::string& err) {
  bool over = false;
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  int open = 2;
  char buf[65536];
  while (open > 0) {
    if (poll(fds, 2, -1) < 0) break;
    for (pollfd& p : fds) {
      if (p.fd < 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(p.fd, buf, sizeof buf);
      if (n <= 0) {
        p.fd = -1;
        --open;
        continue;
      }
      std::string& s = p.fd == out_fd ? out : err;
      if (&s == &out && out.size() + size_t(n) > limit) over = true;
      if (!over || &s == &err) s.append(buf, size_t(n));
    }
  }
  return !over;
}

}  // namespace

Result<std::string> run_git(const fs::path& dir, const std::vector<std::string>& args,
                            size_t limit) {
  std::vector<std::string> full = {"git", "-C", dir.string()};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) return Status::error("cannot run git: pipe failed");
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]), close(out[1]);
    return Status::error("cannot run git: pipe failed");
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "git", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]), close(err[1]);
  std::string o, e;
  const bool within = rc == 0 && drain(out[0], err[0], limit, o, e);
  close(out[0]), close(err[0]);
  if (rc != 0) return Status::error("cannot run git: " + std::string(std::strerror(rc)));
  int st = 0;
  waitpid(pid, &st, 0);
  if (!within) return Status::input_error("git " + args[0] + ": output over the limit");
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    const std::string line = e.substr(0, e.find('\n'));
    return Status::input_error("git " + args[0] + " failed" + (line.empty() ? "" : ": " + line));
  }
  return o;
}

namespace {

struct Blob {
  std::string object, path;
  uint64_t size = 0;
};

// `git ls-tree -r -z -l` lines: "<mode> <type> <object> <size>\t<path>\0"; blobs only.
std::vector<Blob> parse_tree(const std::string& s) {
  std::vector<Blob> out;
  for (size_t i = 0; i < s.size();) {
    const size_t end = s.find('\0', i);
    const std::string line = s.substr(i, end == std::string::npos ? std::string::npos : end - i);
    i = end == std::string::npos ? s.size() : end + 1;
    const size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;
    char mode[16] = {}, type[16] = {}, object[80] = {};
    unsigned long long size = 0;
    if (std::sscanf(line.c_str(), "%15s %15s %79s %llu", mode, type, object, &size) != 4) continue;
    // Regular files only: a symlink (120000) could point anywhere, a submodule has no blob.
    if (std::string(type) != "blob" ||
        (std::string(mode) != "100644" && std::string(mode) != "100755"))
      continue;
    out.push_back({object, line.substr(tab + 1), size});
  }
  return out;
}

// The spec's path relative to the repository's top.
Result<fs::path> repo_path(const std::string& spec, const std::string& path) {
  fs::path p = path;
  if (path.rfind("./", 0) == 0 || path.rfind("../", 0) == 0) {
    auto prefix = run_git(".", {"rev-parse", "--show-prefix"});
    if (!prefix.ok()) return prefix.status();
    std::string pre = *prefix;
    while (!pre.empty() && (pre.back() == '\n' || pre.back() == '\r')) pre.pop_back();
    p = fs::path(pre) / path;
  }
  p = p.lexically_normal();
  if (p.empty() || p.is_absolute() || *p.begin() == "..")
    return Status::input_error(spec + ": the path must lie inside the repository");
  return p;
}

}  // namespace

Result<std::string> materialize_git_manifest(const std::string& spec, const fs::path& into) {
  const size_t colon = spec.find(':');
  const std::string rev = spec.substr(0, colon);
  if (rev.empty() || rev[0] == '-') return Status::input_error(spec + ": not a revision");
  auto top = run_git(".", {"rev-parse", "--show-toplevel"});
  if (!top.ok())
    return Status::input_error(spec + ": not in a git repository (" + top.status().message() + ")");
  std::string root = *top;
  while (!root.empty() && root.back() == '\n') root.pop_back();
  auto commit =
      run_git(root, {"rev-parse", "--verify", "--quiet", "--end-of-options", rev + "^{commit}"});
  if (!commit.ok()) return Status::input_error(spec + ": no revision '" + rev + "' in " + root);
  std::string sha = *commit;
  while (!sha.empty() && sha.back() == '\n') sha.pop_back();
  auto rel = repo_path(spec, spec.substr(colon + 1));
  if (!rel.ok()) return rel.status();
  const fs::path folder = rel->parent_path();
  std::vector<std::string> args = {"ls-tree", "-r", "-z", "-l", "--full-tree", sha};
  if (!folder.empty()) args.insert(args.end(), {"--", folder.string() + "/"});
  auto listing = run_git(root, args);
  if (!listing.ok()) return Status::input_error(spec + ": " + listing.status().message());
  const std::vector<Blob> blobs = parse_tree(*listing);
  if (blobs.size() > kGitMaxFiles)
    return Status::input_error(spec + ": the manifest's folder holds over " +
                               std::to_string(kGitMaxFiles) + " files at " + rev);
  uint64_t total = 0;
  bool found = false;
  for (const Blob& b : blobs) {
    total += b.size;
    found = found || fs::path(b.path) == *rel;
  }
  if (!found) return Status::input_error(spec + ": no file '" + rel->string() + "' at " + rev);
  if (total > kGitMaxBytes)
    return Status::input_error(spec + ": the manifest's folder holds over " +
                               std::to_string(kGitMaxBytes >> 20) + " MiB at " + rev);
  for (const Blob& b : blobs) {
    const fs::path p = fs::path(b.path).lexically_normal();
    if (p.is_absolute() || p.empty() || *p.begin() == "..") continue;  // git refuses them anyway
    auto bytes = run_git(root, {"cat-file", "blob", b.object}, size_t(b.size) + 1);
    if (!bytes.ok()) return Status::error(spec + ": " + bytes.status().message());
    std::error_code ec;
    fs::create_directories((into / p).parent_path(), ec);
    if (Status s = write_file_atomic(into / p, *bytes); !s.ok()) return s;
  }
  return (into / *rel).string();
}

}  // namespace r3dm

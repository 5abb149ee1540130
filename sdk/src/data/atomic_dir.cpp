#include "data/atomic_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "vtla/core/error.hpp"

namespace vtla::data {

namespace fs = std::filesystem;

namespace {

fs::path parent_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

// fsync of one path (a file or a folder); best effort on folders (some file systems refuse it).
void sync_path(const fs::path& p, bool directory, const std::string& target) {
  const int fd = ::open(p.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) throw Error(target, "cannot open '" + p.string() + "' to fsync it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && !directory) throw Error(target, "fsync of '" + p.string() + "' failed: " + std::strerror(err));
}

void sync_tree(const fs::path& dir, const std::string& target) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::file_status s = it->symlink_status(ec);
    if (fs::is_regular_file(s)) sync_path(it->path(), false, target);
    else if (fs::is_directory(s)) sync_path(it->path(), true, target);
  }
  if (ec) throw Error(target, "cannot list '" + dir.string() + "': " + ec.message());
  sync_path(dir, true, target);
}

// mkdtemp of "<parent>/<stem>XXXXXX".
std::string make_temp_dir(const fs::path& parent, const std::string& stem, const std::string& target) {
  std::string pattern = (parent / (stem + "XXXXXX")).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data()))
    throw Error(target, "cannot create a temp folder in '" + parent.string() + "': " + std::strerror(errno));
  return buf.data();
}

std::string temp_prefix(const fs::path& target, const char* kind) { return "." + target.filename().string() + kind; }

}  // namespace

int remove_abandoned_temps(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> dead;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    size_t end = prefix.size();
    while (end < name.size() && end - prefix.size() < 10 && name[end] >= '0' && name[end] <= '9') ++end;
    if (end == prefix.size() || end >= name.size() || name[end] != '-') continue;
    const long pid = std::stol(name.substr(prefix.size(), end - prefix.size()));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // running (or not ours to ask)
    dead.push_back(entry.path());
  }
  int removed = 0;
  for (const fs::path& p : dead) removed += fs::remove_all(p, ec) > 0 && !ec ? 1 : 0;
  return removed;
}

void replace_dir(const fs::path& temp, const fs::path& target) {
  const std::string t = target.string();
  sync_tree(temp, t);
  // A plain rename when there is nothing to replace (it fails with ENOTEMPTY/EEXIST when there is).
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    if (err != ENOTEMPTY && err != EEXIST)
      throw Error(t, "rename from '" + temp.string() + "' failed: " + std::strerror(err));
    if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
      const int xerr = errno;
      if (xerr != EINVAL && xerr != ENOSYS)
        throw Error(t, "exchange with '" + temp.string() + "' failed: " + std::strerror(xerr));
      // No RENAME_EXCHANGE here: the old folder aside, then the new one in (not atomic, see the header).
      const std::string old = make_temp_dir(parent_of(target), temp_prefix(target, ".old-") + std::to_string(::getpid()) + "-", t);
      if (::rename(target.c_str(), old.c_str()) != 0)
        throw Error(t, "cannot move the old folder aside: " + std::string(std::strerror(errno)));
      if (::rename(temp.c_str(), target.c_str()) != 0) {
        const int rerr = errno;
        (void)::rename(old.c_str(), target.c_str());
        throw Error(t, "rename from '" + temp.string() + "' failed: " + std::strerror(rerr));
      }
      std::error_code ec;
      fs::remove_all(old, ec);
    } else {
      std::error_code ec;
      fs::remove_all(temp, ec);  // the old folder, now under the temp name
    }
  }
  sync_path(parent_of(target), true, t);
}

AtomicDir::AtomicDir(std::string target) : target_(std::move(target)) {
  const fs::path t = fs::path(target_).lexically_normal();
  const fs::path parent = parent_of(t);
  swept_ = remove_abandoned_temps(parent, temp_prefix(t, ".tmp-")) + remove_abandoned_temps(parent, temp_prefix(t, ".old-"));
  temp_ = make_temp_dir(parent, temp_prefix(t, ".tmp-") + std::to_string(::getpid()) + "-", target_);
}

AtomicDir::~AtomicDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void AtomicDir::commit() {
  replace_dir(temp_, fs::path(target_).lexically_normal());
  committed_ = true;
}

}  // namespace vtla::data

#include "data/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "data/atomic_dir.hpp"
#include "vtla/core/error.hpp"

namespace vtla::data {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(std::string target, const std::string& suffix) : target_(std::move(target)) {
  const fs::path t(target_);
  const fs::path dir = t.has_parent_path() ? t.parent_path() : fs::path(".");
  // Temp files of writers of this target that died (a kill mid-write) are removed first: their names
  // carry their pid (data/atomic_dir.hpp, remove_abandoned_temps).
  const std::string prefix = "." + t.filename().string() + ".tmp-";
  remove_abandoned_temps(dir, prefix);
  std::string pattern = (dir / (prefix + std::to_string(::getpid()) + "-XXXXXX" + suffix)).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), static_cast<int>(suffix.size()));
  if (fd < 0) throw Error(target_, "cannot create a temp file in '" + dir.string() + "': " + std::strerror(errno));
  (void)::fchmod(fd, 0644);  // mkstemp makes it 0600; the finished file is an ordinary readable one
  ::close(fd);
  temp_ = buf.data();
}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::commit() {
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0) throw Error(target_, "cannot reopen temp file '" + temp_ + "': " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw Error(target_, "fsync of '" + temp_ + "' failed: " + std::strerror(err));
  if (::rename(temp_.c_str(), target_.c_str()) != 0)
    throw Error(target_, "rename from '" + temp_ + "' failed: " + std::strerror(errno));
  committed_ = true;
  // Make the rename durable; best effort (some file systems refuse fsync on directories).
  const fs::path t(target_);
  const std::string dir = t.has_parent_path() ? t.parent_path().string() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace vtla::data

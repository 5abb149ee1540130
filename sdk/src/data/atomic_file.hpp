#pragma once
// Atomic file replacement for the data writers: a uniquely named temp file next to the target
// (same directory, so rename() is atomic), fsync, rename, fsync of the directory. Internal header.
#include <string>

namespace vtla::data {

class AtomicFile {
 public:
  // Creates the (empty) temp file ".<name>.tmp-<pid>-XXXXXX<suffix>" beside `target`, after removing
  // the temp files that writers of the same target left when they died. The suffix lets writers
  // that choose a format by extension (OpenCV's VideoWriter) see the right one.
  explicit AtomicFile(std::string target, const std::string& suffix = "");
  ~AtomicFile();  // removes the temp file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const noexcept { return temp_; }
  const std::string& target() const noexcept { return target_; }
  // fsync(temp), rename(temp, target), fsync(directory). An Error naming the target on failure.
  void commit();

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

}  // namespace vtla::data

#pragma once
// Atomic folder replacement for the writers of multi-file outputs (a policy directory, an ObjTac
// trial): the folder is built under a hidden temp name beside its target, ".<name>.tmp-<pid>-XXXXXX"
// (same parent, so every rename stays on one file system), its files and itself are fsynced, and it
// is put in place in one step: rename() when the target does not exist, renameat2(RENAME_EXCHANGE)
// over an existing one (the old folder ends up at the temp name and is removed). A reader sees the
// whole old folder or the whole new one, never a mix and never none. Internal header.
//
// Where the file system refuses RENAME_EXCHANGE the old folder is renamed aside first
// (".<name>.old-<pid>-XXXXXX") and the new one renamed in: a kill between those two renames leaves
// the target missing (the old copy stays beside it, under that name).
#include <filesystem>
#include <string>

namespace vtla::data {

class AtomicDir {
 public:
  // Creates the (empty) temp folder beside `target` (its parent must exist) and first removes the
  // temp folders that writers of the same target left when they died (abandoned_temps_removed()).
  explicit AtomicDir(std::string target);
  ~AtomicDir();  // removes the temp folder unless commit() succeeded
  AtomicDir(const AtomicDir&) = delete;
  AtomicDir& operator=(const AtomicDir&) = delete;

  const std::string& temp_path() const noexcept { return temp_; }
  const std::string& target() const noexcept { return target_; }
  int abandoned_temps_removed() const noexcept { return swept_; }
  // fsync of the tree, the swap into place, fsync of the parent. An Error naming the target on failure.
  void commit();

 private:
  std::string target_;
  std::string temp_;
  int swept_ = 0;
  bool committed_ = false;
};

// Puts the finished folder `temp` in place of `target` (both in the same parent) as AtomicDir::commit
// does, fsyncing `temp`'s tree first; afterwards `temp` no longer exists. An Error naming `target`.
void replace_dir(const std::filesystem::path& temp, const std::filesystem::path& target);

// Removes the entries of `dir` named "<prefix><pid>-..." whose process <pid> no longer runs on this
// machine (a writer killed mid-write); returns how many it removed. Entries of running processes,
// this one included, are left alone.
int remove_abandoned_temps(const std::filesystem::path& dir, const std::string& prefix);

}  // namespace vtla::data

#pragma once
/// Files: finding the data a suite names, writing results so that a crash, a kill or a full
/// disk never leaves a torn file, and one writer per results folder.

#include <filesystem>
#include <string>

namespace crawlbench::core {

/// Finds a data file named in a suite: absolute; else relative to `suite_dir` or one of its
/// ancestors (so `assets/crawler/robot.yaml` works from `configs/suites/`); else under the
/// installed data folder. Throws core::FileError listing where it looked.
std::filesystem::path resolve_data_path(const std::filesystem::path& path,
                                        const std::filesystem::path& suite_dir);

/// Writes `content` to `file` through a temporary file in the same folder and a rename, so a
/// reader (or a process killed mid-write, even by SIGKILL) sees the old file or the new one,
/// never a mix. On failure (a full disk, say) the temporary file is removed, the old file is
/// left as it was, and a FileError names the file and the system's reason.
void write_file_atomically(const std::filesystem::path& file, const std::string& content);

/// An exclusive lock on a folder, held while the object lives: `.crawlbench.lock` in the
/// folder, locked with flock(2). The kernel drops the lock when the process ends, however it
/// ends, so a killed run never leaves a stale lock. The file holds the holder's pid and command.
class FolderLock {
 public:
  /// Locks `folder` (which must exist) for `purpose` (e.g. "run"). Throws InputError naming
  /// the process that holds it when another process does.
  FolderLock(const std::filesystem::path& folder, const std::string& purpose);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static constexpr const char* kFileName = ".crawlbench.lock";

 private:
  int fd_ = -1;
};

}  // namespace crawlbench::core

#pragma once
/// An exclusive lock on an output folder for as long as the object lives
/// (flock on `<folder>/.lock`): two studies writing the same folder delete
/// each other's datasets. The kernel releases the lock when the process ends,
/// however it ends, so a crashed study leaves no stale lock.
#include <filesystem>

namespace skidvio {

class FolderLock {
 public:
  /// Creates the folder if needed. Throws InputError naming the folder when
  /// another process holds its lock, or when the lock file cannot be made.
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace skidvio

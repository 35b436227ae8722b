#pragma once
// One writer per output folder: an exclusive advisory lock (flock) on FOLDER/.lock, held for the
// lifetime of a FolderLock. A second process (or a second FolderLock in this one) that asks for
// the same folder is refused at once with an InputError instead of waiting or writing beside the
// first. The kernel drops the lock when the holder exits, however it ends (SIGKILL included), so
// a stale .lock file never blocks a later run; the file itself is left in place (removing it
// would let a third process lock a new file while the second still holds the old one).
//
// **Example**:
//   FolderLock lock(out_dir, "--out " + out_dir.string());  // before anything is written there
#include <filesystem>
#include <string>

namespace fingering {

class FolderLock {
 public:
  /// Locks `folder` (which must exist). InputError "<what>: another run is writing into this
  /// folder" when it is held, "<what>: cannot lock the folder (<OS error>)" when the lock file
  /// cannot be made.
  FolderLock(const std::filesystem::path& folder, const std::string& what);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  FolderLock(FolderLock&& o) noexcept;
  FolderLock& operator=(FolderLock&& o) noexcept;
  ~FolderLock();

  /// The lock file's name in the folder.
  static constexpr const char* kFileName = ".lock";

 private:
  int fd_ = -1;
};

}  // namespace fingering

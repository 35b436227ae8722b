// FolderLock: a second lock on the same folder is refused at once while the first is held (a
// second descriptor in this process conflicts exactly as another process would: flock locks
// belong to the open file), and is granted once the first is released; a child process that
// dies holding it (SIGKILL) releases it.
#include "fingering/core/folder_lock.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <optional>
#include <string>

#include "fingering/testing/input_error.hpp"

namespace fingering {
namespace {

namespace fs = std::filesystem;

struct Folder {
  Folder() {
    std::string t = (fs::temp_directory_path() / "fingering_lock_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

TEST(FolderLock, ASecondLockIsRefusedUntilTheFirstIsReleased) {
  Folder d;
  std::optional<FolderLock> first;
  first.emplace(d.path, "out A");
  EXPECT_TRUE(fs::exists(d.path / FolderLock::kFileName));
  EXPECT_INPUT_ERROR(FolderLock(d.path, "out B"), "out B: another run is writing into this folder");
  first.reset();
  FolderLock again(d.path, "out B");  // granted now
  FolderLock moved = std::move(again);
  EXPECT_INPUT_ERROR(FolderLock(d.path, "out C"), "out C: another run is writing into this folder");
}

TEST(FolderLock, AMissingFolderIsOneLine) {
  Folder d;
  EXPECT_THROW(FolderLock(d.path / "no" / "such", "out X"), InputError);
}

TEST(FolderLock, AKilledHolderReleasesIt) {
  Folder d;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    FolderLock held(d.path, "child");
    const char ok = 1;
    if (::write(ready[1], &ok, 1) != 1) ::_exit(1);
    ::pause();  // until killed
    ::_exit(0);
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1);  // the child holds the lock now
  ::close(ready[0]);
  EXPECT_INPUT_ERROR(FolderLock(d.path, "parent"),
                     "parent: another run is writing into this folder");
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  FolderLock after(d.path, "parent");  // the kernel dropped the dead holder's lock
}

}  // namespace
}  // namespace fingering

// AtomicOutput: failures are one line with the OS error, and SIGINT/SIGTERM during a write
// removes the temporary file (a real child process is signalled while its output is open).
#include "fingering/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  Scratch() {
    std::string t = (fs::temp_directory_path() / "fingering_atomic_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path)) names.push_back(e.path().filename());
    return names;
  }
  fs::path path;
};

// Forks a child that opens `outputs` AtomicOutputs in `dir` (temporary files created and
// partly written), tells the parent, and waits; the parent sends `sig`. Returns the child's
// wait status and what the folder held while the child waited.
int signal_mid_write(const fs::path& dir, int outputs, int sig, std::vector<std::string>& seen) {
  int ready[2];
  if (::pipe(ready) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::close(ready[0]);
    std::vector<std::unique_ptr<AtomicOutput>> outs;
    for (int k = 0; k < outputs; ++k) {
      outs.push_back(std::make_unique<AtomicOutput>(dir / ("out" + std::to_string(k) + ".h5")));
      outs.back()->write_all("partial", 7);
    }
    const char c = 'r';
    if (::write(ready[1], &c, 1) != 1) std::_Exit(3);
    for (;;) ::pause();  // "mid-write": until the signal ends us
  }
  ::close(ready[1]);
  char c = 0;
  const bool got = ::read(ready[0], &c, 1) == 1;
  ::close(ready[0]);
  for (const auto& e : fs::directory_iterator(dir)) seen.push_back(e.path().filename());
  if (got) ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(AtomicFile, SigtermRemovesTheTemporaryFiles) {
  for (int sig : {SIGTERM, SIGINT}) {
    Scratch dir;
    std::vector<std::string> seen;
    const int status = signal_mid_write(dir.path, 3, sig, seen);
    EXPECT_EQ(seen.size(), 3u) << "three temporary files while the child writes";
    for (const auto& name : seen) EXPECT_NE(name.find(".tmp-"), std::string::npos) << name;
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child ends by the signal, as without our handler";
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_TRUE(dir.entries().empty()) << dir.entries().front();
  }
}

TEST(TempFolder, RemovedWithWhatItHoldsUnlessReleased) {
  Scratch dir;
  fs::path staged;
  {
    TempFolder f(dir.path / "frames");
    staged = f.path();
    EXPECT_EQ(staged.parent_path(), dir.path);
    EXPECT_EQ(staged.filename().string().rfind(".frames.tmp-", 0), 0u) << staged;
    std::ofstream(staged / "a.png") << "x";
  }
  EXPECT_FALSE(fs::exists(staged));
  {
    TempFolder f(dir.path / "frames");
    staged = f.path();
    fs::rename(staged, dir.path / "frames");  // published
    f.release();
  }
  EXPECT_TRUE(fs::is_directory(dir.path / "frames"));
  EXPECT_THROW(TempFolder(dir.path / "no-such-folder" / "frames"), InputError);
}

TEST(TempFolder, SigtermRemovesTheStagedFilesAndTheFolder) {
  for (int sig : {SIGTERM, SIGINT}) {
    Scratch dir;
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(ready[0]);
      TempFolder f(dir.path / "frames");
      for (int k = 0; k < 300; ++k) {  // more names than one getdents64 buffer holds
        std::ofstream(f.path() / ("staged_" + std::to_string(k) + ".png")) << "partial";
      }
      const char c = 'r';
      if (::write(ready[1], &c, 1) != 1) std::_Exit(3);
      for (;;) ::pause();
    }
    ::close(ready[1]);
    char c = 0;
    const bool got = ::read(ready[0], &c, 1) == 1;
    ::close(ready[0]);
    ASSERT_TRUE(got);
    ASSERT_EQ(dir.entries().size(), 1u);
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_TRUE(dir.entries().empty()) << dir.entries().front();
  }
}

TEST(AtomicFile, FailuresNameTheTargetAndTheOsError) {
  Scratch dir;
  const auto missing = dir.path / "no" / "x.txt";
  try {
    write_text_atomically(missing, "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing.string() + ": cannot create (No such file or directory)");
  }
  const auto target = dir.path / "x.txt";
  write_text_atomically(target, "whole");
  std::ifstream in(target);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "whole");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"x.txt"});
}

}  // namespace
}  // namespace fingering

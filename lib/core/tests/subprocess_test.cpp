// run_child on real programs: what it returns for output, exit codes, signals and a missing
// program. (Signal forwarding to the child is tested end to end in tests/cli/test_report.py.)
#include "fingering/core/subprocess.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <csignal>

namespace fingering {
namespace {

TEST(Subprocess, CapturesStdoutAndExitCode) {
  const ChildResult r = run_child({"/bin/sh", "-c", "echo one; echo two; exit 3"}, true);
  EXPECT_EQ(r.spawn_error, 0);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.forwarded, 0);
  EXPECT_EQ(r.output, "one\ntwo\n");
}

TEST(Subprocess, WithoutCaptureOutputIsEmpty) {
  const ChildResult r = run_child({"/bin/sh", "-c", "exit 0"}, false);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.output.empty());
}

TEST(Subprocess, SearchesPathAndPassesArgumentsVerbatim) {
  // No shell in between: quotes and spaces arrive as one argument.
  const ChildResult r = run_child({"printf", "%s|", "a b", "'c'"}, true);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "a b|'c'|");
}

TEST(Subprocess, KilledChildReportsItsSignal) {
  const ChildResult r = run_child({"/bin/sh", "-c", "kill -KILL $$"}, false);
  EXPECT_EQ(r.spawn_error, 0);
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_EQ(r.forwarded, 0);
}

TEST(Subprocess, MergedStderrArrivesInTheOutput) {
  const ChildResult r = run_child({"/bin/sh", "-c", "echo out; echo err >&2"}, true, true);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "out\nerr\n");
}

TEST(Subprocess, MissingProgramOnPathIsASpawnError) {
  const ChildResult r = run_child({"fingering-no-such-program-on-path"}, true);
  EXPECT_EQ(r.spawn_error, ENOENT);
  EXPECT_TRUE(r.output.empty());
}

TEST(Subprocess, MissingProgramIsASpawnError) {
  const ChildResult r = run_child({"/nonexistent/fingering-no-such-program"}, true);
  EXPECT_EQ(r.spawn_error, ENOENT);
}

}  // namespace
}  // namespace fingering

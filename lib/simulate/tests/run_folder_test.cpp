// The run folder's completion and its lock (issue 23 #6, #7): a run stopped after its merge but
// before the completion marker (the XDMF file not yet written) is not complete, and --resume
// finishes it - the merge again from the parts, the XDMF file, the marker - and removes the
// temporary files a SIGKILL left; a second run or resume into a folder whose lock is held is
// refused before it touches anything.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "fingering/core/folder_lock.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/simulate/run.hpp"
#include "fingering/testing/input_error.hpp"
#include "tiny_run.hpp"

namespace fingering::simulate {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("fingering_run_folder_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

void touch(const fs::path& p) { std::ofstream(p) << "left by a killed run\n"; }

// Every snapshot's step and positions.
std::vector<std::pair<std::int64_t, std::vector<Eigen::Vector3d>>> positions(const fs::path& h5) {
  particles::Hdf5SnapshotReader in(h5);
  std::vector<std::pair<std::int64_t, std::vector<Eigen::Vector3d>>> out;
  particles::Snapshot s;
  while (in.next(s)) out.emplace_back(s.step, s.position_m);
  return out;
}

RunOptions quiet_options(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir;
  o.quiet = true;
  return o;
}

TEST(RunFolder, AStopBeforeTheMarkerIsFinishedByResume) {
  const fs::path full = scratch("full"), part = scratch("part");
  run_fresh(testing::tiny_run(), quiet_options(full));
  EXPECT_TRUE(fs::exists(full / kCompleteMarker));
  EXPECT_FALSE(fs::exists(full / ".parts"));
  EXPECT_TRUE(run_is_complete(full));

  RunOptions o = quiet_options(part);
  o.stop_before_marker = true;
  run_fresh(testing::tiny_run(), o);
  ASSERT_TRUE(fs::exists(part / "particles.h5"));
  ASSERT_TRUE(fs::exists(part / ".parts"));
  EXPECT_FALSE(fs::exists(part / kCompleteMarker));
  // As if stopped between particles.h5 and particles.xdmf, and killed during earlier writes.
  fs::remove(part / "particles.xdmf");
  touch(part / ".particles.h5.tmp-99999-0");
  touch(part / ".log.csv.tmp-99999-1");
  touch(part / ".parts" / ".part_000004.h5.tmp-99999-2");
  EXPECT_FALSE(run_is_complete(part));

  const RunSummary s = run_resume(part, std::nullopt, quiet_options(part));
  EXPECT_EQ(s.steps, 300);
  EXPECT_EQ(s.snapshots, 4u);
  EXPECT_TRUE(fs::exists(part / "particles.xdmf"));
  EXPECT_TRUE(fs::exists(part / kCompleteMarker));
  EXPECT_FALSE(fs::exists(part / ".parts"));
  for (const auto& e : fs::directory_iterator(part))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  const auto a = positions(full / "particles.h5"), b = positions(part / "particles.h5");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(a == b);  // bit for bit

  EXPECT_INPUT_ERROR(run_resume(part, std::nullopt, quiet_options(part)),
                     "resume " + part.string() + ": the run is already complete");
  // A folder made before the marker: complete once its parts are gone.
  fs::remove(full / kCompleteMarker);
  EXPECT_TRUE(run_is_complete(full));
  fs::remove_all(full);
  fs::remove_all(part);
}

TEST(RunFolder, ASecondRunIntoALockedFolderIsRefusedAndTouchesNothing) {
  const fs::path dir = scratch("locked");
  RunOptions o = quiet_options(dir);
  o.stop_after_steps = 150;
  run_fresh(testing::tiny_run(), o);
  const auto listing = [&dir] {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(e.path());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> before = listing();
  {
    // The other run: a lock held elsewhere (another descriptor conflicts as another process's).
    const FolderLock other(dir, "other run");
    RunOptions force = quiet_options(dir);
    force.force = true;
    EXPECT_INPUT_ERROR(run_fresh(testing::tiny_run(), force),
                       "out_dir " + dir.string() + ": another run is writing into this folder");
    EXPECT_INPUT_ERROR(run_resume(dir, std::nullopt, quiet_options(dir)),
                       "resume " + dir.string() + ": another run is writing into this folder");
    EXPECT_EQ(listing(), before);
  }
  // Released: the resume goes ahead.
  EXPECT_EQ(run_resume(dir, std::nullopt, quiet_options(dir)).steps, 300);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fingering::simulate

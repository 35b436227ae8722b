// Format detection and the checks analyses call (require_columns, validate_snapshot).
#include <gtest/gtest.h>

#include "fingering/particles/checks.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;

TEST(Format, DetectsByContentNotName) {
  ScratchDir dir;
  EXPECT_EQ(detect_format(dir.write("a.h5", "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n0\n")),
            ParticleFormat::kDumpCustom);
  EXPECT_EQ(detect_format(dir.write("b.txt", "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ENTRIES\n0\n")),
            ParticleFormat::kDumpLocal);
  // ITEM: TIME / UNITS may come first.
  EXPECT_EQ(
      detect_format(dir.write(
          "c", "ITEM: UNITS\nsi\nITEM: TIME\n0.1\nITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n0\n")),
      ParticleFormat::kDumpCustom);
  Snapshot s;
  s.id = {1};
  s.position_m = {Eigen::Vector3d::Zero()};
  write_hdf5_snapshots(dir.file("d.dump"), {s});
  EXPECT_EQ(detect_format(dir.file("d.dump")), ParticleFormat::kHdf5);
  const auto junk = dir.write("junk.txt", "x y z\n1 2 3\n");
  expect_input_error([&] { (void)detect_format(junk); },
                     {junk.string(), "not a particle file", "ITEM: TIMESTEP"});
  const auto empty = dir.write("empty", "");
  expect_input_error([&] { (void)detect_format(empty); }, {empty.string(), "not a particle file"});
  expect_input_error([&] { (void)detect_format(dir.file("missing")); }, {"missing", "cannot open"});
}

TEST(Format, RealSamplesAreRecognised) {
  const auto dir = testing::samples();
  EXPECT_EQ(detect_format(dir / "dump.settled.txt"), ParticleFormat::kDumpCustom);
  EXPECT_EQ(detect_format(dir / "dump.vibrated.txt"), ParticleFormat::kDumpCustom);
  EXPECT_EQ(detect_format(dir / "pair.settled.local"), ParticleFormat::kDumpLocal);
  EXPECT_EQ(detect_format(dir / "wall.vibrated.local"), ParticleFormat::kDumpLocal);
}

TEST(Format, NamesForTheFormatFlag) {
  EXPECT_EQ(parse_particle_format("custom", "--format"), ParticleFormat::kDumpCustom);
  EXPECT_EQ(parse_particle_format("local", "--format"), ParticleFormat::kDumpLocal);
  EXPECT_EQ(parse_particle_format("hdf5", "--format"), ParticleFormat::kHdf5);
  EXPECT_EQ(parse_particle_format("h5", "--format"), ParticleFormat::kHdf5);
  // The spellings `fingering dumps --format` offers (issue 10: it offered dump_custom, which the
  // parser refused).
  EXPECT_EQ(parse_particle_format("dump_custom", "--format"), ParticleFormat::kDumpCustom);
  EXPECT_EQ(parse_particle_format("dump_local", "--format"), ParticleFormat::kDumpLocal);
  for (auto f : {ParticleFormat::kDumpCustom, ParticleFormat::kDumpLocal, ParticleFormat::kHdf5}) {
    EXPECT_EQ(parse_particle_format(format_name(f), "--format"), f);
  }
  expect_input_error([] { (void)parse_particle_format("vtk", "--format"); },
                     {"--format", "'vtk'", "dump_custom, dump_local or hdf5"});
}

TEST(RequireColumns, NamesTheMissingColumnAndTheAnalysis) {
  ScratchDir dir;
  const auto p = dir.write(
      "few.dump",
      "ITEM: TIMESTEP\n3\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id type x y z radius density\n1 1 0.1 0.2 0.3 0.01 2500\n2 2 0.4 0.5 0.6 0.02 "
      "6000\n");
  const Snapshot s = read_dump_custom(p).at(0);
  EXPECT_NO_THROW(require_columns(s, {"id", "type", "x", "y", "z", "radius"}, "rendering"));
  // mass is derived from density and radius; density is present.
  EXPECT_NO_THROW(require_columns(s, {"mass", "density", "diameter"}, "volume fraction"));
  expect_input_error(
      [&] {
        require_columns(s, {"x", "vx", "vy", "vz"}, "coarse-grained velocity");
      },
      {p.string() + ":1:",
       "column 'vx' is missing",
       "needed for coarse-grained velocity",
       "(the snapshot has: id type x y z radius density)"});
  expect_input_error(
      [&] { require_columns(s, std::vector<std::string>{"fz"}, "contact stress check"); },
      {"'fz'", "contact stress check"});
  expect_input_error([&] { require_columns(s, {"time"}, "growth rates"); },
                     {"has no time", "growth rates"});
  expect_input_error([&] { require_columns(s, {"c_stress[1]"}, "a custom analysis"); },
                     {"'c_stress[1]'"});
  DumpCustomOptions o;
  o.timestep_s = 1e-5;
  EXPECT_NO_THROW(require_columns(read_dump_custom(p, o).at(0), {"time"}, "growth rates"));
}

TEST(ValidateSnapshot, CatchesBrokenInvariants) {
  Snapshot s;
  s.source = "gen:1";
  s.id = {1, 2, 3};
  s.position_m.assign(3, Eigen::Vector3d::Zero());
  EXPECT_NO_THROW(validate_snapshot(s));
  s.velocity_m_per_s.assign(2, Eigen::Vector3d::Zero());
  expect_input_error([&] { validate_snapshot(s); },
                     {"gen:1", "velocity has 2 entries, expected 3 (or none)"});
  s.velocity_m_per_s.clear();
  s.box.lo = {1, 0, 0};
  expect_input_error([&] { validate_snapshot(s); }, {"gen:1", "box"});
  s.box.lo = {0, 0, 0};
  s.time_s = std::nan("");
  expect_input_error([&] { validate_snapshot(s); }, {"gen:1", "time"});
}

}  // namespace
}  // namespace fingering::particles

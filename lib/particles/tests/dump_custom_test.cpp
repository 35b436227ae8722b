// dump custom reader: synthetic files built from a known ground truth, and every error path.
#include "fingering/particles/dump_custom.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <sstream>

#include "dump_truth.hpp"
#include "fingering/particles/checks.hpp"
#include "line_reader.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;
using namespace dump_truth;

TEST(DumpCustom, ReadsTheLiggghtsColumnSetExactly) {
  ScratchDir dir;
  const Truth t = make_truth(50, 1);
  const auto path = dir.write("a.dump", dump_text(t, kAll));
  const auto snaps = read_dump_custom(path, dt(1e-5));
  ASSERT_EQ(snaps.size(), 1u);
  const Snapshot& s = snaps[0];
  expect_matches(s, t);  // %.17g round-trips, so equality is exact
  EXPECT_EQ(s.step, 1000);
  EXPECT_TRUE(s.time_known);
  EXPECT_DOUBLE_EQ(s.time_s, 1000 * 1e-5);
  EXPECT_EQ(s.box.lo, t.box.lo);
  EXPECT_EQ(s.box.hi, t.box.hi);
  EXPECT_TRUE(s.box.periodic[0] && s.box.periodic[1] && !s.box.periodic[2]);
  EXPECT_EQ(s.columns, kAll);
  EXPECT_EQ(s.source, path.string() + ":1");
  EXPECT_TRUE(s.has_velocity() && s.has_force() && s.has_omega() && s.has_radius() && s.has_mass());
  EXPECT_FALSE(s.has_density());
}

TEST(DumpCustom, ColumnsInAnyOrderAndUnknownColumnsSkipped) {
  ScratchDir dir;
  const Truth t = make_truth(40, 2);
  const std::vector<std::string> cols = {"omegaz",
                                         "mass",
                                         "c_stress[1]",
                                         "z",
                                         "vx",
                                         "id",
                                         "fy",
                                         "radius",
                                         "y",
                                         "type",
                                         "fz",
                                         "vz",
                                         "omegax",
                                         "x",
                                         "fx",
                                         "vy",
                                         "omegay",
                                         "ix"};
  const auto snaps = read_dump_custom(dir.write("b.dump", dump_text(t, cols)));
  ASSERT_EQ(snaps.size(), 1u);
  expect_matches(snaps[0], t);
  EXPECT_FALSE(snaps[0].time_known) << "no time step given and no time in the file";
}

TEST(DumpCustom, ManySnapshotsPerFileStreamOneByOne) {
  ScratchDir dir;
  std::string text;
  std::vector<Truth> truths;
  for (int k = 0; k < 4; ++k) {
    Truth t = make_truth(10 + 7 * static_cast<std::size_t>(k), 10u + static_cast<unsigned>(k));
    t.step = 5000 * k;
    // The column set changes half-way (the reader must rebuild its column plan).
    text += dump_text(t, k < 2 ? kAll : std::vector<std::string>{"id", "x", "y", "z", "radius"});
    truths.push_back(t);
  }
  const auto path = dir.write("multi.dump", text);
  DumpCustomReader reader(path, dt(2e-5));
  Snapshot s;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(reader.next(s)) << k;
    expect_matches(s, truths[static_cast<std::size_t>(k)]);
    EXPECT_EQ(s.step, 5000 * k);
    EXPECT_DOUBLE_EQ(s.time_s, 5000 * k * 2e-5);
    EXPECT_EQ(s.has_velocity(), k < 2);
    EXPECT_EQ(s.has_type(), k < 2);
  }
  EXPECT_FALSE(reader.next(s));
  EXPECT_FALSE(reader.next(s));
  EXPECT_EQ(reader.count(), 4u);
  // The optional<> form agrees.
  DumpCustomReader again(path);
  int n = 0;
  while (auto snap = again.next()) ++n;
  EXPECT_EQ(n, 4);
}

TEST(DumpCustom, SmallBlocksAndLongLinesGiveTheSameResult) {
  ScratchDir dir;
  Truth t = make_truth(2000, 3);
  // A header line far longer than the smallest block (4096 bytes).
  std::vector<std::string> cols = kAll;
  for (int k = 1; k <= 600; ++k) cols.push_back("c_extra[" + std::to_string(k) + "]");
  std::string text = dump_text(t, cols) + dump_text(t, kAll);
  const auto path = dir.write("blocks.dump", text);
  const auto big = read_dump_custom(path);
  const auto small = read_dump_custom(path, [] {
    DumpCustomOptions o;
    o.block_bytes = 4096;
    return o;
  }());
  ASSERT_EQ(big.size(), 2u);
  ASSERT_EQ(small.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    expect_matches(big[k], t);
    expect_matches(small[k], t);
  }
  EXPECT_EQ(small[1].source, path.string() + ":" + std::to_string(9 + 2000 + 1));
}

TEST(DumpCustom, ScaledCoordinatesAreMappedThroughTheBox) {
  ScratchDir dir;
  const Truth t = make_truth(30, 4);
  const auto snaps = read_dump_custom(
      dir.write("s.dump", dump_text(t, {"id", "type", "xs", "ys", "zs", "radius", "mass"})));
  ASSERT_EQ(snaps.size(), 1u);
  expect_matches(snaps[0], t, 1e-15);
  // Scaled unwrapped, and a mix of plain and scaled axes.
  const auto mixed = read_dump_custom(dir.write("m.dump", dump_text(t, {"id", "xsu", "y", "zs"})));
  expect_matches(mixed[0], t, 1e-15);
}

TEST(DumpCustom, DiameterAndDensityAreConverted) {
  ScratchDir dir;
  const Truth t = make_truth(30, 5);
  const auto s = read_dump_custom(
      dir.write("d.dump", dump_text(t, {"id", "x", "y", "z", "diameter", "density"})))[0];
  ASSERT_TRUE(s.has_radius());
  ASSERT_TRUE(s.has_mass());
  ASSERT_TRUE(s.has_density());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s.radius_m[i], t.r[i], 1e-18);
    EXPECT_NEAR(s.mass_kg[i], t.m[i], 1e-12 * t.m[i]);
    const double rho = t.type[i] == 1 ? 2500.0 : 6000.0;
    EXPECT_NEAR(s.density_kg_per_m3[i], rho, 1e-9 * rho);
  }
  // With both radius and diameter, radius wins; with mass and density, mass is kept as given.
  const auto both = read_dump_custom(dir.write(
      "e.dump", dump_text(t, {"id", "x", "y", "z", "diameter", "radius", "mass", "density"})))[0];
  for (std::size_t i = 0; i < both.size(); ++i) {
    EXPECT_EQ(both.radius_m[i], t.r[i]);
    EXPECT_EQ(both.mass_kg[i], t.m[i]);
  }
}

TEST(DumpCustom, UnitScaleConvertsEveryQuantity) {
  ScratchDir dir;
  const Truth t = make_truth(20, 6);
  const auto path = dir.write("u.dump", dump_text(t, kAll));
  const UnitScale cgs{.length_m = 1e-2, .mass_kg = 1e-3, .time_s = 1.0, .style = ""};
  const auto s = read_dump_custom(path, with_units(cgs))[0];
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR((s.position_m[i] - 1e-2 * t.x[i]).norm(), 0.0, 1e-18);
    EXPECT_NEAR((s.velocity_m_per_s[i] - 1e-2 * t.v[i]).norm(), 0.0, 1e-16);
    EXPECT_NEAR((s.force_n[i] - 1e-5 * t.f[i]).norm(), 0.0, 1e-20);
    EXPECT_NEAR(s.radius_m[i], 1e-2 * t.r[i], 1e-18);
    EXPECT_NEAR(s.mass_kg[i], 1e-3 * t.m[i], 1e-18);
  }
  EXPECT_NEAR(s.box.hi[0], 1e-2 * t.box.hi[0], 1e-18);
  // A time unit scales omega and the time item.
  const UnitScale ms{.length_m = 1.0, .mass_kg = 1.0, .time_s = 1e-3, .style = ""};
  const auto s2 = read_dump_custom(
      dir.write("t.dump", dump_text(t, kAll, "pp pp ff", "ITEM: TIME\n2.5\n")), with_units(ms))[0];
  EXPECT_NEAR(s2.omega_rad_per_s[0][0], t.w[0][0] * 1e3, 1e-9);
  EXPECT_NEAR(s2.velocity_m_per_s[0][0], t.v[0][0] * 1e3, 1e-12);
  EXPECT_DOUBLE_EQ(s2.time_s, 2.5e-3);
}

TEST(DumpCustom, TimeFromTimeItemOrColumnWinsOverTimestep) {
  ScratchDir dir;
  Truth t = make_truth(5, 7);
  const auto item = read_dump_custom(
      dir.write("ti.dump", dump_text(t, kAll, "pp pp ff", "ITEM: UNITS\nsi\nITEM: TIME\n0.125\n")),
      dt(1e-5))[0];
  EXPECT_TRUE(item.time_known);
  EXPECT_DOUBLE_EQ(item.time_s, 0.125);
  std::string text = dump_text(t, {"id", "x", "y", "z", "time"});
  // value() writes 42 for the time column.
  const auto col = read_dump_custom(dir.write("tc.dump", text), dt(1e-5))[0];
  EXPECT_DOUBLE_EQ(col.time_s, 42.0);
}

TEST(DumpCustom, CrlfLinesAndMissingFinalNewline) {
  ScratchDir dir;
  const Truth t = make_truth(8, 8);
  std::string text = dump_text(t, kAll);
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  crlf.pop_back();  // drop the last '\n'
  crlf.pop_back();  // and its '\r'
  const auto s = read_dump_custom(dir.write("crlf.dump", crlf));
  ASSERT_EQ(s.size(), 1u);
  expect_matches(s[0], t);
}

TEST(DumpCustom, EmptySnapshotAndEmptyFile) {
  ScratchDir dir;
  Truth t = make_truth(0, 9);
  const auto s = read_dump_custom(dir.write("zero.dump", dump_text(t, kAll)));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].size(), 0u);
  EXPECT_TRUE(read_dump_custom(dir.write("empty.dump", "")).empty());
  EXPECT_TRUE(read_dump_custom(dir.write("blank.dump", "\n\n  \n")).empty());
}

}  // namespace
}  // namespace fingering::particles

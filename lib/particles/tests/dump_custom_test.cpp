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

#include "fingering/particles/checks.hpp"
#include "line_reader.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;

struct Truth {
  std::int64_t step = 1000;
  Box box;
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<Eigen::Vector3d> x, v, f, w;
  std::vector<double> r, m;
};

Truth make_truth(std::size_t n, unsigned seed) {
  Truth t;
  t.box.lo = {-0.001, 0.0, -0.002};
  t.box.hi = {0.041, 0.006, 0.045};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    t.id.push_back(static_cast<std::int64_t>(3 * i + 7));  // not 1..N, not sorted below
    t.type.push_back(u(rng) < 0.5 ? 1 : 2);
    Eigen::Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = t.box.lo[a] + u(rng) * (t.box.hi[a] - t.box.lo[a]);
    t.x.push_back(x);
    t.v.push_back(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.1);
    t.f.push_back(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 1e-4);
    t.w.push_back(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 10.0);
    const double r = 0.0005 + 0.0005 * u(rng);
    t.r.push_back(r);
    t.m.push_back((t.type.back() == 1 ? 2500.0 : 6000.0) * 4.0 / 3.0 * std::numbers::pi * r * r *
                  r);
  }
  // Shuffle the order, as LIGGGHTS writes atoms in memory order.
  std::vector<std::size_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = i;
  std::shuffle(p.begin(), p.end(), rng);
  Truth s = t;
  for (std::size_t i = 0; i < n; ++i) {
    s.id[i] = t.id[p[i]];
    s.type[i] = t.type[p[i]];
    s.x[i] = t.x[p[i]];
    s.v[i] = t.v[p[i]];
    s.f[i] = t.f[p[i]];
    s.w[i] = t.w[p[i]];
    s.r[i] = t.r[p[i]];
    s.m[i] = t.m[p[i]];
  }
  return s;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Value of a named column for atom i.
std::string value(const Truth& t, std::size_t i, const std::string& c) {
  const double vol = 4.0 / 3.0 * std::numbers::pi * t.r[i] * t.r[i] * t.r[i];
  if (c == "id") return std::to_string(t.id[i]);
  if (c == "type") return std::to_string(t.type[i]);
  for (int a = 0; a < 3; ++a) {
    const std::string ax(1, "xyz"[a]);
    if (c == ax || c == ax + "u") return num(t.x[i][a]);
    if (c == ax + "s" || c == ax + "su")
      return num((t.x[i][a] - t.box.lo[a]) / (t.box.hi[a] - t.box.lo[a]));
    if (c == "v" + ax) return num(t.v[i][a]);
    if (c == "f" + ax) return num(t.f[i][a]);
    if (c == "omega" + ax) return num(t.w[i][a]);
  }
  if (c == "radius") return num(t.r[i]);
  if (c == "diameter") return num(2.0 * t.r[i]);
  if (c == "mass") return num(t.m[i]);
  if (c == "density") return num(t.m[i] / vol);
  return "42";  // unknown columns: some number
}

std::string dump_text(const Truth& t,
                      const std::vector<std::string>& cols,
                      const std::string& flags = "pp pp ff",
                      const std::string& prefix = "") {
  std::ostringstream o;
  o << prefix << "ITEM: TIMESTEP\n"
    << t.step << "\nITEM: NUMBER OF ATOMS\n"
    << t.id.size() << "\nITEM: BOX BOUNDS " << flags << "\n";
  for (int a = 0; a < 3; ++a) o << num(t.box.lo[a]) << " " << num(t.box.hi[a]) << "\n";
  o << "ITEM: ATOMS";
  for (const auto& c : cols) o << " " << c;
  o << " \n";
  for (std::size_t i = 0; i < t.id.size(); ++i) {
    for (const auto& c : cols) o << value(t, i, c) << " ";
    o << "\n";
  }
  return o.str();
}

// Options (GCC 12 warns about designated initializers that leave members out).
DumpCustomOptions dt(double timestep_s) {
  DumpCustomOptions o;
  o.timestep_s = timestep_s;
  return o;
}
DumpCustomOptions with_units(const UnitScale& u) {
  DumpCustomOptions o;
  o.units = u;
  return o;
}
UnitScale length_unit(double m) {
  UnitScale u;
  u.length_m = m;
  return u;
}

const std::vector<std::string> kAll = {"id",
                                       "type",
                                       "x",
                                       "y",
                                       "z",
                                       "vx",
                                       "vy",
                                       "vz",
                                       "fx",
                                       "fy",
                                       "fz",
                                       "radius",
                                       "mass",
                                       "omegax",
                                       "omegay",
                                       "omegaz"};

void expect_matches(const Snapshot& s, const Truth& t, double tol = 0.0) {
  ASSERT_EQ(s.size(), t.id.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.id[i], t.id[i]);
    if (s.has_type()) {
      EXPECT_EQ(s.type[i], t.type[i]);
    }
    EXPECT_LE((s.position_m[i] - t.x[i]).norm(), tol) << i;
    if (s.has_velocity()) {
      EXPECT_LE((s.velocity_m_per_s[i] - t.v[i]).norm(), tol) << i;
    }
    if (s.has_force()) {
      EXPECT_LE((s.force_n[i] - t.f[i]).norm(), tol) << i;
    }
    if (s.has_omega()) {
      EXPECT_LE((s.omega_rad_per_s[i] - t.w[i]).norm(), tol) << i;
    }
    if (s.has_radius()) {
      EXPECT_EQ(s.radius_m[i], t.r[i]) << i;
    }
    if (s.has_mass()) {
      EXPECT_EQ(s.mass_kg[i], t.m[i]) << i;
    }
  }
}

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

// ------------------------------------------------------------------ errors, each with file:line

struct Bad {
  ScratchDir dir;
  Truth t = make_truth(5, 11);
  std::string good = dump_text(t, kAll);  // lines: 1..9 header, 10..14 atoms
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    std::istringstream in(good);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  static std::string join(const std::vector<std::string>& ls) {
    std::string s;
    for (const auto& l : ls) s += l + "\n";
    return s;
  }
};

TEST(DumpCustomErrors, TruncatedSnapshot) {
  Bad b;
  auto ls = b.lines();
  ls.resize(12);  // header + 3 of 5 atoms
  const auto p = b.dir.write("trunc.dump", Bad::join(ls));
  expect_input_error([&] { read_dump_custom(p); },
                     {p.string() + ":13:", "3 of 5 atom lines", "truncated"});
  // Truncated inside the header.
  ls.resize(4);
  const auto q = b.dir.write("trunc_header.dump", Bad::join(ls));
  expect_input_error([&] { read_dump_custom(q); }, {q.string() + ":5:", "truncated"});
  ls.resize(3);
  const auto r = b.dir.write("trunc_value.dump", Bad::join(ls));
  expect_input_error([&] { read_dump_custom(r); },
                     {r.string() + ":4:", "NUMBER OF ATOMS", "truncated"});
}

TEST(DumpCustomErrors, NanAndInf) {
  Bad b;
  auto ls = b.lines();
  ls[10] = "8 1 0.001 0.002 0.003 nan 0 0 0 0 0 0.0005 1e-6 0 0 0";
  const auto p = b.dir.write("nan.dump", Bad::join(ls));
  expect_input_error([&] { read_dump_custom(p); },
                     {p.string() + ":11:", "column 'vx'", "NaN or inf"});
  ls[10] = "8 1 0.001 0.002 0.003 0 0 0 0 0 0 0.0005 1e-6 0 -inf 0";
  const auto q = b.dir.write("inf.dump", Bad::join(ls));
  expect_input_error([&] { read_dump_custom(q); },
                     {q.string() + ":11:", "column 'omegay'", "'-inf'"});
}

TEST(DumpCustomErrors, AtomCountDisagreesWithHeader) {
  Bad b;
  auto ls = b.lines();
  // Too few lines before the next snapshot.
  auto fewer = ls;
  fewer.erase(fewer.begin() + 13);
  const auto p = b.dir.write("fewer.dump", Bad::join(fewer) + b.good);
  expect_input_error([&] { read_dump_custom(p); },
                     {p.string() + ":14:", "NUMBER OF ATOMS is 5 but only 4"});
  // Too many.
  auto more = ls;
  more.push_back(ls.back());
  const auto q = b.dir.write("more.dump", Bad::join(more));
  expect_input_error([&] { read_dump_custom(q); }, {q.string() + ":15:", "more atom lines", "(5)"});
  // A count that cannot fit in the file.
  auto huge = ls;
  huge[3] = "99999999999";
  const auto r = b.dir.write("huge.dump", Bad::join(huge));
  expect_input_error([&] { read_dump_custom(r); }, {r.string() + ":4:", "cannot fit"});
}

TEST(DumpCustomErrors, NonNumericTokensAndColumnCounts) {
  Bad b;
  auto ls = b.lines();
  auto a = ls;
  a[11] = "10 1 0.001 0.0o2 0.003 0 0 0 0 0 0 0.0005 1e-6 0 0 0";
  const auto p = b.dir.write("alpha.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(p); },
                     {p.string() + ":12:", "column 'y'", "expected a number", "'0.0o2'"});
  a = ls;
  a[9] = "1x 1 0.001 0.002 0.003 0 0 0 0 0 0 0.0005 1e-6 0 0 0";
  const auto q = b.dir.write("id.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(q); }, {q.string() + ":10:", "column 'id'", "integer"});
  a = ls;
  a[12] = "13 1 0.001 0.002 0.003 0 0 0 0 0 0 0.0005 1e-6 0 0";
  const auto r = b.dir.write("short.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(r); },
                     {r.string() + ":13:", "expected 16 values", "got 15"});
  a[12] = "13 1 0.001 0.002 0.003 0 0 0 0 0 0 0.0005 1e-6 0 0 0 7";
  const auto s = b.dir.write("long.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(s); },
                     {s.string() + ":13:", "expected 16 values", "got 17"});
  a = ls;
  a[1] = "12a";
  const auto u = b.dir.write("step.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(u); },
                     {u.string() + ":2:", "integer after 'ITEM: TIMESTEP'"});
}

TEST(DumpCustomErrors, NonPositiveRadiusOrMassAndDuplicateIds) {
  Bad b;
  auto ls = b.lines();
  auto a = ls;
  a[10] = "8 1 0.001 0.002 0.003 0 0 0 0 0 0 0 1e-6 0 0 0";
  const auto p = b.dir.write("r0.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(p); },
                     {p.string() + ":11:", "column 'radius' must be > 0"});
  a = ls;
  a[13] = a[10];  // line 14 repeats the id of line 11
  const auto q = b.dir.write("dup.dump", Bad::join(a));
  const std::string id = a[10].substr(0, a[10].find(' '));
  expect_input_error([&] { read_dump_custom(q); },
                     {q.string() + ":14:", "id " + id + " appears twice", "line 11"});
  // The check can be turned off.
  EXPECT_NO_THROW(read_dump_custom(q, [] {
    DumpCustomOptions o;
    o.check_unique_ids = false;
    return o;
  }()));
}

TEST(DumpCustomErrors, HeaderProblems) {
  Bad b;
  auto ls = b.lines();
  auto a = ls;
  a[8] = "ITEM: ATOMS type x y z";
  const auto p = b.dir.write("noid.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(p); }, {p.string() + ":9:", "no 'id' column"});
  a[8] = "ITEM: ATOMS id x z vx vy vz";
  const auto q = b.dir.write("noy.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(q); },
                     {q.string() + ":9:", "no position column for y"});
  a[8] = "ITEM: ATOMS id x y z vx vy";
  const auto r = b.dir.write("partial.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(r); }, {r.string() + ":9:", "vx vy but not vz"});
  a[8] = "ITEM: ATOMS id x y z x";
  const auto s = b.dir.write("twice.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(s); }, {s.string() + ":9:", "'x' appears twice"});
  a = ls;
  a[4] = "ITEM: BOX BOUNDS xy xz yz pp pp pp";
  const auto t = b.dir.write("tri.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(t); }, {t.string() + ":5:", "triclinic"});
  a = ls;
  a[5] = "0 0.04 0.001";
  const auto u = b.dir.write("tri2.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(u); }, {u.string() + ":6:", "triclinic"});
  a = ls;
  a[2] = "ITEM: NUMBER OF ENTRIES";
  const auto v = b.dir.write("local.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(v); }, {v.string() + ":3:", "dump local"});
  a = ls;
  a[0] = "TIMESTEP";
  const auto w = b.dir.write("noitem.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(w); },
                     {w.string() + ":1:", "expected an 'ITEM:' line"});
  a = ls;
  a.insert(a.begin(), {"ITEM: UNITS", "lj"});
  const auto x = b.dir.write("lj.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(x); }, {x.string() + ":2:", "units lj"});
  EXPECT_NO_THROW(read_dump_custom(x, with_units(length_unit(1e-3))));
  a = ls;
  a.erase(a.begin() + 4, a.begin() + 8);  // no BOX BOUNDS
  const auto y = b.dir.write("nobox.dump", Bad::join(a));
  expect_input_error([&] { read_dump_custom(y); }, {y.string() + ":5:", "no 'ITEM: BOX BOUNDS'"});
}

TEST(DumpCustomErrors, FilesAndOptions) {
  ScratchDir dir;
  const auto missing = dir.file("nope.dump");
  expect_input_error([&] { DumpCustomReader r(missing); }, {missing.string(), "cannot open"});
  expect_input_error([&] { DumpCustomReader r(dir.path()); }, {dir.path().string(), "folder"});
  const auto p = dir.write("ok.dump", "");
  expect_input_error([&] { DumpCustomReader r(p, dt(-1.0)); }, {p.string(), "time step"});
  expect_input_error([&] { DumpCustomReader r(p, with_units(length_unit(0.0))); },
                     {p.string(), "unit scale"});
}

// ------------------------------------------------------------------ the fast number parser

TEST(NumberParsing, FastPathAgreesWithFromCharsBitForBit) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> ex(-30, 30);
  int fast = 0;
  for (int k = 0; k < 300000; ++k) {
    const double x = mant(rng) * std::pow(10.0, ex(rng));
    char b[64];
    switch (k % 5) {
      case 0:
        std::snprintf(b, sizeof b, "%g", x);
        break;
      case 1:
        std::snprintf(b, sizeof b, "%.17g", x);
        break;
      case 2:
        std::snprintf(b, sizeof b, "%.6e", x);
        break;
      case 3:
        std::snprintf(b, sizeof b, "%.3f", x);
        break;
      default:
        std::snprintf(b, sizeof b, "%.10g", x);
        break;
    }
    const char* e = b + std::strlen(b);
    double expect = 0.0;
    auto [ptr, ec] = std::from_chars(b, e, expect);
    ASSERT_TRUE(ec == std::errc() && ptr == e) << b;
    double got = 0.0;
    ASSERT_TRUE(detail::scan_double(b, e, got)) << b;
    ASSERT_EQ(std::memcmp(&got, &expect, sizeof got), 0)
        << b << " fast " << got << " from_chars " << expect;
    double tmp = 0.0;
    if (detail::parse_double_prefix(b, e, tmp) == e) ++fast;
  }
  EXPECT_GT(fast, 150000) << "the fast path should take most dump-style tokens";
  // Tokens the fast path must refuse or reject.
  double v = 0.0;
  for (const char* bad : {"", "-", ".", "e5", "1e", "1.5x", "--1", "0x10", "1e+"}) {
    EXPECT_FALSE(detail::scan_double(bad, bad + std::strlen(bad), v)) << bad;
  }
  for (const char* ok :
       {"1.", ".5", "-0", "1E3", "123456789012345678901234", "1e300", "2.5e-300"}) {
    EXPECT_TRUE(detail::scan_double(ok, ok + std::strlen(ok), v)) << ok;
  }
  EXPECT_TRUE(detail::scan_double("nan", "nan" + 3, v));
  EXPECT_TRUE(std::isnan(v));
}

TEST(NumberParsing, IntegerIdsAcceptIntegralFloats) {
  std::int64_t v = 0;
  auto scan = [&](const char* s) { return detail::scan_int64(s, s + std::strlen(s), v); };
  EXPECT_TRUE(scan("1234"));
  EXPECT_EQ(v, 1234);
  EXPECT_TRUE(scan("12.0"));
  EXPECT_EQ(v, 12);
  EXPECT_TRUE(scan("1.5e3"));
  EXPECT_EQ(v, 1500);
  EXPECT_FALSE(scan("12.5"));
  EXPECT_FALSE(scan("abc"));
  EXPECT_TRUE(detail::id_lost_digits("1.23457e+06", 1234570));
  EXPECT_FALSE(detail::id_lost_digits("999999", 999999));
  EXPECT_FALSE(detail::id_lost_digits("1234567", 1234567));
}

}  // namespace
}  // namespace fingering::particles

// HDF5 snapshot files: round trips (exact), attributes an outside reader relies on (checked with
// the HDF5 C API directly, not through our reader), atomic writing, and bad files.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "fingering/particles/checks.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/dump_local.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/testing/input_error.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;

Snapshot make_snapshot(std::size_t n, unsigned seed, bool full) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Snapshot s;
  s.step = 12345 + seed;
  s.time_s = 0.12345 + seed;
  s.time_known = true;
  s.box.lo = {-0.001, 0.0, -0.002};
  s.box.hi = {0.041, 0.006, 0.045};
  s.box.periodic = {false, true, false};
  s.source = "made-up:" + std::to_string(seed);
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<std::int64_t>(1000 + 2 * i));
    s.position_m.emplace_back(u(rng), u(rng), u(rng));
    if (full) {
      s.type.push_back(1 + static_cast<int>(i % 2));
      s.velocity_m_per_s.emplace_back(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      s.radius_m.push_back(0.0005 + 1e-4 * u(rng));
      s.mass_kg.push_back(1e-6 * (1.0 + u(rng)));
      s.density_kg_per_m3.push_back(2500.0 + u(rng));
      s.force_n.emplace_back(u(rng), u(rng), u(rng));
      s.omega_rad_per_s.emplace_back(u(rng), u(rng), u(rng));
    }
  }
  return s;
}

Contacts make_contacts(const Snapshot& s, std::size_t m, unsigned seed, bool wall) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Contacts c;
  c.step = s.step;
  c.source = "made-up contacts";
  for (std::size_t k = 0; k < m; ++k) {
    c.id_i.push_back(s.id[rng() % s.size()]);
    c.id_j.push_back(wall ? Contacts::kWallId : s.id[rng() % s.size()]);
    c.force_on_i_n.emplace_back(u(rng), u(rng), u(rng));
    c.position_i_m.emplace_back(u(rng), u(rng), u(rng));
    if (wall) {
      c.contact_point_m.emplace_back(u(rng), u(rng), 0.0);
      c.wall_mesh_id.push_back(static_cast<int>(rng() % 3));
    } else {
      c.position_j_m.emplace_back(u(rng), u(rng), u(rng));
      c.periodic.push_back(static_cast<std::uint8_t>(rng() % 2));
    }
  }
  return c;
}

void expect_equal(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.time_known, b.time_known);
  EXPECT_EQ(a.box.lo, b.box.lo);
  EXPECT_EQ(a.box.hi, b.box.hi);
  EXPECT_EQ(a.box.periodic, b.box.periodic);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.position_m, b.position_m);
  EXPECT_EQ(a.velocity_m_per_s, b.velocity_m_per_s);
  EXPECT_EQ(a.radius_m, b.radius_m);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.density_kg_per_m3, b.density_kg_per_m3);
  EXPECT_EQ(a.force_n, b.force_n);
  EXPECT_EQ(a.omega_rad_per_s, b.omega_rad_per_s);
}

void expect_equal(const Contacts& a, const Contacts& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.id_i, b.id_i);
  EXPECT_EQ(a.id_j, b.id_j);
  EXPECT_EQ(a.force_on_i_n, b.force_on_i_n);
  EXPECT_EQ(a.contact_point_m, b.contact_point_m);
  EXPECT_EQ(a.position_i_m, b.position_i_m);
  EXPECT_EQ(a.position_j_m, b.position_j_m);
  EXPECT_EQ(a.periodic, b.periodic);
  EXPECT_EQ(a.wall_mesh_id, b.wall_mesh_id);
}

// Reads a string attribute with the plain C API.
std::string attr_string(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "<missing>";
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string buf(H5Tget_size(t), '\0');
  H5Aread(a, t, buf.data());
  H5Tclose(t);
  H5Aclose(a);
  return buf.substr(0, buf.find('\0'));
}

TEST(Hdf5, RoundTripIsExactForEveryField) {
  ScratchDir dir;
  const auto path = dir.file("run.h5");
  const Snapshot a = make_snapshot(500, 1, true);
  const Snapshot b = make_snapshot(7, 2, false);  // only id and position
  Snapshot c = make_snapshot(0, 3, true);         // an empty snapshot
  const Contacts ca = make_contacts(a, 900, 4, false);
  const Contacts cb = make_contacts(b, 5, 5, true);
  {
    Hdf5SnapshotWriter out(path);
    out.write(a, &ca);
    out.write(b, &cb);
    out.write(c);
    EXPECT_EQ(out.count(), 3u);
    EXPECT_FALSE(std::filesystem::exists(path)) << "nothing at the target before commit()";
    out.commit();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(detect_format(path), ParticleFormat::kHdf5);
  Hdf5SnapshotReader in(path);
  ASSERT_EQ(in.size(), 3u);
  expect_equal(in.read(0), a);
  expect_equal(in.read(1), b);
  expect_equal(in.read(2), c);
  EXPECT_TRUE(in.has_contacts(0));
  EXPECT_TRUE(in.has_contacts(1));
  EXPECT_FALSE(in.has_contacts(2));
  Contacts got;
  ASSERT_TRUE(in.read_contacts(0, got));
  expect_equal(got, ca);
  ASSERT_TRUE(in.read_contacts(1, got));
  expect_equal(got, cb);
  EXPECT_EQ(got.box.periodic, b.box.periodic);
  EXPECT_FALSE(in.read_contacts(2, got));
  EXPECT_EQ(got.size(), 0u);
  // Streaming gives the same, in order.
  Snapshot s;
  Contacts sc;
  int k = 0;
  while (in.next(s, &sc)) {
    EXPECT_EQ(s.step, (k == 0 ? a : k == 1 ? b : c).step);
    EXPECT_EQ(sc.size(), k == 0 ? ca.size() : k == 1 ? cb.size() : 0u);
    ++k;
  }
  EXPECT_EQ(k, 3);
  // What the reader reports for provenance and columns.
  const Snapshot rb = in.read(1);
  EXPECT_EQ(rb.source, path.string() + ":/snapshots/000001");
  EXPECT_EQ(rb.columns, (std::vector<std::string>{"id", "x", "y", "z"}));
  EXPECT_FALSE(rb.has_velocity());
  EXPECT_EQ(in.read(0).columns.size(),
            17u);  // id type x y z vx vy vz radius mass density fx fy fz omega*3
}

TEST(Hdf5, GasFieldsRoundTripBesideTheirSnapshot) {
  ScratchDir dir;
  const auto path = dir.file("gas.h5");
  const Snapshot a = make_snapshot(20, 1, true);
  GasFields g;
  g.cells = {3, 2, 4};
  g.origin_m = {0.0, 0.001, -0.0005};
  g.spacing_m = {0.005, 0.005, 0.005};
  for (std::size_t c = 0; c < 24; ++c) {
    g.void_fraction.push_back(0.4 + 0.01 * static_cast<double>(c));
    g.pressure_pa.push_back(1.2e5 + static_cast<double>(c));
    g.velocity_m_per_s.emplace_back(0.1 * static_cast<double>(c), -1.0, 2.0);
  }
  {
    Hdf5SnapshotWriter out(path);
    out.write(a, nullptr, &g);
    out.write(a);  // no gas
    GasFields bad = g;
    bad.pressure_pa.pop_back();
    EXPECT_INPUT_ERROR(out.write(a, nullptr, &bad),
                       "made-up:1: gas fields do not match their grid");
    out.commit();
  }
  Hdf5SnapshotReader in(path);
  ASSERT_EQ(in.size(), 2u);
  GasFields r;
  ASSERT_TRUE(in.read_gas(0, r));
  EXPECT_EQ(r.cells, g.cells);
  EXPECT_EQ(r.origin_m, g.origin_m);
  EXPECT_EQ(r.spacing_m, g.spacing_m);
  EXPECT_EQ(r.void_fraction, g.void_fraction);
  EXPECT_EQ(r.pressure_pa, g.pressure_pa);
  EXPECT_EQ(r.velocity_m_per_s, g.velocity_m_per_s);
  // The cell (i, j, k) = (2, 1, 3) is at [k][j][i] of the (nz, ny, nx) dataset: flat index
  // i + nx (j + ny k) = 2 + 3 (1 + 2 * 3) = 23, the last one.
  EXPECT_EQ(r.pressure_pa[23], 1.2e5 + 23.0);
  EXPECT_FALSE(in.has_gas(1));
  EXPECT_FALSE(in.read_gas(1, r));
  EXPECT_TRUE(r.empty());
}

TEST(Hdf5, AttributesAndUnitsAreInTheFile) {
  ScratchDir dir;
  const auto path = dir.file("attrs.h5");
  const Snapshot a = make_snapshot(20, 1, true);
  const Contacts ca = make_contacts(a, 10, 2, false);
  Hdf5WriteOptions options;
  options.creator = "unit test";
  {
    Hdf5SnapshotWriter out(path, options);
    out.write(a, &ca);
    out.commit();
  }
  // Plain HDF5, as h5py or another program would see it.
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(attr_string(f, "format"), "fingering-particles");
  EXPECT_NE(attr_string(f, "creator").find("unit test"), std::string::npos);
  int version = 0;
  const hid_t va = H5Aopen(f, "format_version", H5P_DEFAULT);
  H5Aread(va, H5T_NATIVE_INT, &version);
  H5Aclose(va);
  EXPECT_EQ(version, kHdf5FormatVersion);
  const hid_t g = H5Gopen2(f, "/snapshots/000000", H5P_DEFAULT);
  ASSERT_GE(g, 0);
  std::int64_t step = 0;
  const hid_t sa = H5Aopen(g, "step", H5P_DEFAULT);
  H5Aread(sa, H5T_NATIVE_INT64, &step);
  H5Aclose(sa);
  EXPECT_EQ(step, a.step);
  double lo[3] = {0, 0, 0};
  const hid_t la = H5Aopen(g, "box_lo_m", H5P_DEFAULT);
  H5Aread(la, H5T_NATIVE_DOUBLE, lo);
  H5Aclose(la);
  EXPECT_EQ(lo[2], a.box.lo[2]);
  EXPECT_EQ(attr_string(g, "origin"), a.source);
  const std::pair<const char*, const char*> units[] = {{"id", "1"},
                                                       {"type", "1"},
                                                       {"position", "m"},
                                                       {"velocity", "m/s"},
                                                       {"radius", "m"},
                                                       {"mass", "kg"},
                                                       {"density", "kg/m^3"},
                                                       {"force", "N"},
                                                       {"omega", "rad/s"},
                                                       {"contacts/id_i", "1"},
                                                       {"contacts/force", "N"},
                                                       {"contacts/position_j", "m"}};
  for (const auto& [name, unit] : units) {
    const hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    ASSERT_GE(d, 0) << name;
    EXPECT_EQ(attr_string(d, "units"), unit) << name;
    // Shapes: N or N x 3.
    const hid_t sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
    const bool vector = std::string(name).find("position") != std::string::npos ||
                        std::string(name) == "velocity" ||
                        std::string(name).find("force") != std::string::npos ||
                        std::string(name) == "omega";
    EXPECT_EQ(rank, vector ? 2 : 1) << name;
    if (vector) {
      EXPECT_EQ(dims[1], 3u) << name;
    }
    H5Sclose(sp);
    H5Dclose(d);
  }
  H5Gclose(g);
  H5Fclose(f);
}

TEST(Hdf5, UncompressedAndCompressedReadTheSame) {
  ScratchDir dir;
  const Snapshot a = make_snapshot(70000, 9, true);  // more rows than one chunk
  Hdf5WriteOptions plain;
  plain.compression_level = 0;
  write_hdf5_snapshots(dir.file("plain.h5"), {a}, nullptr, plain);
  write_hdf5_snapshots(dir.file("gzip.h5"), {a});
  expect_equal(Hdf5SnapshotReader(dir.file("plain.h5")).read(0), a);
  expect_equal(Hdf5SnapshotReader(dir.file("gzip.h5")).read(0), a);
  Hdf5WriteOptions bad;
  bad.compression_level = 12;
  expect_input_error([&] { Hdf5SnapshotWriter w(dir.file("x.h5"), bad); }, {"x.h5", "compression"});
}

// Files larger than memory go straight to disk (in_memory = false): the same bytes on reading,
// and without commit nothing left behind either.
TEST(Hdf5, DiskBackedWriterReadsTheSameAndLeavesNothingWithoutCommit) {
  ScratchDir dir;
  const Snapshot a = make_snapshot(70000, 9, true), b = make_snapshot(500, 3, false);
  Hdf5WriteOptions disk;
  disk.in_memory = false;
  write_hdf5_snapshots(dir.file("disk.h5"), {a, b}, nullptr, disk);
  write_hdf5_snapshots(dir.file("memory.h5"), {a, b});
  const Hdf5SnapshotReader on_disk(dir.file("disk.h5")), in_memory(dir.file("memory.h5"));
  ASSERT_EQ(on_disk.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    expect_equal(on_disk.read(i), i == 0 ? a : b);
    expect_equal(in_memory.read(i), i == 0 ? a : b);
  }
  {
    Hdf5SnapshotWriter out(dir.file("never.h5"), disk);
    out.write(a);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("never.h5")));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 2u) << "the temporary file must be removed too";
}

TEST(Hdf5, NoCommitLeavesNothingBehind) {
  ScratchDir dir;
  const auto path = dir.file("never.h5");
  {
    Hdf5SnapshotWriter out(path);
    out.write(make_snapshot(10, 1, true));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "the temporary file must be removed too";
  expect_input_error([&] { Hdf5SnapshotWriter w(dir.file("nofolder/x.h5")); },
                     {"nofolder", "does not exist"});
}

TEST(Hdf5, WriterRejectsInvalidSnapshots) {
  ScratchDir dir;
  Hdf5SnapshotWriter out(dir.file("bad.h5"));
  Snapshot s = make_snapshot(10, 1, true);
  s.position_m[3][1] = std::nan("");
  expect_input_error([&] { out.write(s); }, {"made-up:1", "position of entry 3", "NaN"});
  s = make_snapshot(10, 1, true);
  s.id[5] = s.id[2];
  expect_input_error([&] { out.write(s); }, {"made-up:1", "appears twice"});
  s = make_snapshot(10, 1, true);
  s.radius_m[0] = 0.0;
  expect_input_error([&] { out.write(s); }, {"radius of entry 0", "> 0"});
  s = make_snapshot(10, 1, true);
  s.mass_kg.pop_back();
  expect_input_error([&] { out.write(s); }, {"mass has 9 entries, expected 10"});
  s = make_snapshot(10, 1, true);
  Contacts c = make_contacts(s, 4, 2, false);
  c.force_on_i_n[1][0] = std::numeric_limits<double>::infinity();
  expect_input_error([&] { out.write(s, &c); }, {"made-up contacts", "force of entry 1"});
  EXPECT_EQ(out.count(), 0u);
}

TEST(Hdf5, ReaderRejectsOtherFiles) {
  ScratchDir dir;
  const auto text = dir.write("text.h5", "ITEM: TIMESTEP\n0\n");
  expect_input_error([&] { Hdf5SnapshotReader r(text); }, {text.string(), "not an HDF5 file"});
  expect_input_error([&] { Hdf5SnapshotReader r(dir.file("missing.h5")); },
                     {"missing.h5", "no such file"});
  // An HDF5 file of someone else's.
  const auto other = dir.file("other.h5");
  {
    const hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
  }
  expect_input_error([&] { Hdf5SnapshotReader r(other); },
                     {other.string(), "not a fingering particle file"});
  // A newer format version, and a dataset whose length disagrees with id.
  const auto newer = dir.file("newer.h5");
  write_hdf5_snapshots(newer, {make_snapshot(10, 1, true)});
  {
    const hid_t f = H5Fopen(newer.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    const int v = 99;
    H5Awrite(a, H5T_NATIVE_INT, &v);
    H5Aclose(a);
    H5Fclose(f);
  }
  expect_input_error([&] { Hdf5SnapshotReader r(newer); }, {newer.string(), "format_version 99"});
  const auto shorter = dir.file("short.h5");
  write_hdf5_snapshots(shorter, {make_snapshot(10, 1, true)});
  {
    const hid_t f = H5Fopen(shorter.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gopen2(f, "/snapshots/000000", H5P_DEFAULT);
    H5Ldelete(g, "mass", H5P_DEFAULT);
    const hsize_t n = 9;
    const hid_t sp = H5Screate_simple(1, &n, nullptr);
    const hid_t d =
        H5Dcreate2(g, "mass", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::vector<double> m(9, 1e-6);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data());
    H5Dclose(d);
    H5Sclose(sp);
    H5Gclose(g);
    H5Fclose(f);
  }
  Hdf5SnapshotReader r(shorter);
  expect_input_error([&] { (void)r.read(0); },
                     {shorter.string() + ":/snapshots/000000/mass", "9 rows, expected 10"});
}

// Replaces dataset `name` of `group` by a chunked one of `rows` x `cols` doubles to which nothing
// is written: HDF5 stores no chunk of it, so the file stays a few kB whatever it declares.
void declare_unwritten(const std::filesystem::path& file,
                       const char* group,
                       const char* name,
                       hsize_t rows,
                       hsize_t cols) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t g = H5Gopen2(f, group, H5P_DEFAULT);
  H5Ldelete(g, name, H5P_DEFAULT);
  const hsize_t dims[2] = {rows, cols};
  const hsize_t chunk[2] = {std::min<hsize_t>(rows, 4096), cols};
  const int rank = cols == 1 ? 1 : 2;
  const hid_t sp = H5Screate_simple(rank, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, rank, chunk);
  H5Dclose(H5Dcreate2(g, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  H5Pclose(dcpl);
  H5Sclose(sp);
  H5Gclose(g);
  H5Fclose(f);
}

// Issue 23 #5: what a file declares is checked against the file and the memory budget before
// anything is allocated for it (a few kB declaring 2e9 particles ended in std::bad_alloc).
TEST(Hdf5, DeclaredSizesAreCheckedBeforeAllocating) {
  ScratchDir dir;
  const auto huge = dir.file("huge.h5");
  write_hdf5_snapshots(huge, {make_snapshot(10, 1, true)});
  declare_unwritten(huge, "/snapshots/000000", "id", 2000000000, 1);
  EXPECT_LT(std::filesystem::file_size(huge), 100000u);
  {
    SCOPED_TRACE("huge");
    Hdf5SnapshotReader r(huge);
    expect_input_error([&] { (void)r.read(0); },
                       {huge.string() + ":/snapshots/000000: the 2e+09 particles it declares",
                        "more than the memory limit"});
  }
  // Within the budget, but the file does not hold the data it declares.
  const auto hollow = dir.file("hollow.h5");
  write_hdf5_snapshots(hollow, {make_snapshot(10, 1, true)});
  declare_unwritten(hollow, "/snapshots/000000", "mass", 10, 1);
  {
    SCOPED_TRACE("hollow");
    Hdf5SnapshotReader r(hollow);
    expect_input_error([&] { (void)r.read(0); },
                       {hollow.string() + ":/snapshots/000000/mass: declares 80 B of data but "
                                          "the file holds only 0 B of it"});
  }
  // A gas grid of 2000^3 cells; then one of 20^3 whose pressure was never written (deflate:
  // the file must hold at least 1/1032 of the declared bytes).
  const auto grid = dir.file("grid.h5");
  {
    GasFields g;
    g.cells = {1, 1, 2};
    g.spacing_m = {0.005, 0.005, 0.005};
    g.void_fraction = {0.5, 0.5};
    g.pressure_pa = {1e5, 1e5};
    g.velocity_m_per_s = {{0, 0, 1}, {0, 0, 1}};
    Hdf5SnapshotWriter out(grid);
    out.write(make_snapshot(10, 1, true), nullptr, &g);
    out.commit();
  }
  {
    const hid_t f = H5Fopen(grid.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gopen2(f, "/snapshots/000000/gas", H5P_DEFAULT);
    const hid_t a = H5Aopen(g, "cells", H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const int cells[3] = {2000, 2000, 2000};
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT, cells), 0);
    H5Aclose(a);
    H5Gclose(g);
    H5Fclose(f);
  }
  {
    SCOPED_TRACE("grid");
    Hdf5SnapshotReader r(grid);
    GasFields g;
    expect_input_error([&] { (void)r.read_gas(0, g); },
                       {grid.string() + ":/snapshots/000000/gas: the gas grid of 8e+09 cells",
                        "more than the memory limit"});
  }
  const auto hollow_grid = dir.file("hollow_grid.h5");
  {
    GasFields g;
    g.cells = {20, 20, 20};
    g.spacing_m = {0.005, 0.005, 0.005};
    g.void_fraction.assign(8000, 0.5);
    g.pressure_pa.assign(8000, 1e5);
    g.velocity_m_per_s.assign(8000, Eigen::Vector3d(0, 0, 1));
    Hdf5SnapshotWriter out(hollow_grid);
    out.write(make_snapshot(10, 1, true), nullptr, &g);
    out.commit();
  }
  {
    const hid_t f = H5Fopen(hollow_grid.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gopen2(f, "/snapshots/000000/gas", H5P_DEFAULT);
    H5Ldelete(g, "pressure", H5P_DEFAULT);
    const hsize_t dims[3] = {20, 20, 20}, chunk[3] = {5, 5, 5};
    const hid_t sp = H5Screate_simple(3, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 3, chunk);
    H5Pset_deflate(dcpl, 1);
    H5Dclose(H5Dcreate2(g, "pressure", H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT));
    H5Pclose(dcpl);
    H5Sclose(sp);
    H5Gclose(g);
    H5Fclose(f);
    SCOPED_TRACE("hollow grid");
    Hdf5SnapshotReader r(hollow_grid);
    GasFields back;
    expect_input_error([&] { (void)r.read_gas(0, back); },
                       {hollow_grid.string() + ":/snapshots/000000/gas/pressure: declares",
                        "but the file holds only 0 B of it"});
  }
}

TEST(Hdf5, ReaderTakesUtf8StringAttributes) {
  // h5py writes str attributes as variable-length UTF-8; the reader must accept them.
  ScratchDir dir;
  const auto path = dir.file("utf8.h5");
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    const hid_t sp = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "format", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    const char* value = "fingering-particles";
    H5Awrite(a, t, &value);
    H5Aclose(a);
    const int version = 1;
    const hid_t v = H5Acreate2(f, "format_version", H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(v, H5T_NATIVE_INT, &version);
    H5Aclose(v);
    H5Gclose(H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(sp);
    H5Tclose(t);
    H5Fclose(f);
  }
  EXPECT_EQ(Hdf5SnapshotReader(path).size(), 0u);
}

TEST(Hdf5, TruncatedFileIsOneLineNamingIt) {
  ScratchDir dir;
  const auto whole = dir.file("whole.h5");
  write_hdf5_snapshots(whole, {make_snapshot(5000, 1, true)});
  const auto cut = dir.file("cut.h5");
  std::filesystem::copy_file(whole, cut);
  std::filesystem::resize_file(cut, std::filesystem::file_size(whole) / 2);
  try {
    Hdf5SnapshotReader r(cut);
    FAIL() << "a truncated file was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(cut.string() + ": cannot open HDF5 file (HDF5: truncated file", 0), 0u)
        << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(Hdf5, LiggghtsSampleSurvivesTheRoundTrip) {
  ScratchDir dir;
  DumpCustomOptions o;
  o.timestep_s = 1e-5;
  const Snapshot s = read_dump_custom(testing::samples() / "dump.settled.txt", o).at(0);
  DumpLocalOptions lo;
  lo.layout = ContactLayout::from_keywords("pos id force");
  const Contacts c = read_dump_local(testing::samples() / "pair.settled.local", lo).at(0);
  const auto path = dir.file("settled.h5");
  const std::vector<Contacts> contacts = {c};
  write_hdf5_snapshots(path, {s}, &contacts);
  Hdf5SnapshotReader in(path);
  const Snapshot back = in.read(0);
  expect_equal(back, s);
  EXPECT_EQ(back.columns.size(), 16u);
  Contacts cb;
  ASSERT_TRUE(in.read_contacts(0, cb));
  expect_equal(cb, c);
  check_contacts(cb, back);
  // The compressed file is smaller than the two text files it holds.
  EXPECT_LT(std::filesystem::file_size(path),
            std::filesystem::file_size(testing::samples() / "dump.settled.txt") +
                std::filesystem::file_size(testing::samples() / "pair.settled.local"));
}

}  // namespace
}  // namespace fingering::particles

namespace fingering::particles {
namespace {

// Sets the string attribute `name` of object `path` in `file` (replacing it).
void set_string_attr(const std::filesystem::path& file,
                     const char* path,
                     const char* name,
                     const std::string& value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t o = H5Oopen(f, path, H5P_DEFAULT);
  if (H5Aexists(o, name) > 0) H5Adelete(o, name);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, value.size());
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, value.data());
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  H5Oclose(o);
  H5Fclose(f);
}

std::string read_error(const std::filesystem::path& file, bool gas) {
  try {
    Hdf5SnapshotReader in(file);
    Snapshot s;
    GasFields g;
    Contacts c;
    while (in.next(s, &c, gas ? &g : nullptr)) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Issue 23 #12: positions written in mm (units = "mm") were read as metres without a word; a
// unit other than the SI one the reader takes is refused, naming the dataset. No attribute, or
// the SI one, reads as before.
TEST(Hdf5, AUnitOtherThanSiIsRefusedNamingTheDataset) {
  ScratchDir dir;
  const auto path = dir.file("mm.h5");
  {
    Hdf5SnapshotWriter out(path);
    out.write(make_snapshot(20, 1, true));
    out.commit();
  }
  EXPECT_EQ(read_error(path, false), "");
  set_string_attr(path, "/snapshots/000000/position", "units", "mm");
  EXPECT_EQ(read_error(path, false),
            path.string() +
                ":/snapshots/000000/position: units = 'mm', expected 'm' (the toolkit's HDF5 "
                "files hold SI values; convert the dataset to m)");
  set_string_attr(path, "/snapshots/000000/position", "units", "m");
  set_string_attr(path, "/snapshots/000000/velocity", "units", "mm/s");
  EXPECT_NE(read_error(path, false).find("velocity: units = 'mm/s', expected 'm/s'"),
            std::string::npos);
}

// Issue 23 #12: a NaN or negative gas void fraction in particles.h5 was stored by `dumps` as it
// came; the reader refuses it naming the dataset and the entry.
TEST(Hdf5, GasFieldsOutsideTheirRangeAreRefusedNamingTheDataset) {
  const Snapshot a = make_snapshot(20, 1, true);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -0.2, 1.5}) {
    ScratchDir dir;
    const auto path = dir.file("eps.h5");
    GasFields g;
    g.cells = {3, 2, 4};
    g.origin_m = {0.0, 0.0, 0.0};
    g.spacing_m = {0.005, 0.005, 0.005};
    for (std::size_t c = 0; c < 24; ++c) {
      g.void_fraction.push_back(c == 5 ? bad : 0.5);
      g.pressure_pa.push_back(1.2e5);
      g.velocity_m_per_s.emplace_back(0.0, 0.0, 1.0);
    }
    {
      Hdf5SnapshotWriter out(path);
      out.write(a, nullptr, &g);
      out.commit();
    }
    const std::string e = read_error(path, true);
    EXPECT_NE(e.find(":/snapshots/000000/gas/void_fraction: entry 5 is "), std::string::npos) << e;
    EXPECT_NE(e.find("expected a void fraction in [0, 1]"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace fingering::particles

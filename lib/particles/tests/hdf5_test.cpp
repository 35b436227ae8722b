// HDF5 snapshot files: round trips (exact), attributes an outside reader relies on (checked with
// the HDF5 C API directly, not through our reader), atomic writing (bad files:
// hdf5_bad_input_test.cpp).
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
#include "hdf5_fixtures.hpp"
#include "test_util.hpp"
namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;
using namespace hdf5_fixtures;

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

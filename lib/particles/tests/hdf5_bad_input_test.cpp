// HDF5 snapshot files: what the writer refuses and the files the reader rejects (other formats,
// declared sizes the file cannot hold, truncation), each with a one-line error naming the file.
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

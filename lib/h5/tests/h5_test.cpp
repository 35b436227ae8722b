// lib/h5: handles close what they own, files being written reach the disk only at commit (and
// leave nothing behind otherwise), and every failure is one line naming the file and the object.
#include "fingering/h5/h5.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::h5 {
namespace {

namespace fs = std::filesystem;

class H5 : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("fingering_h5_test_" + std::string(info->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// The names in the test folder, hidden temporary files included.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }
  fs::path dir_;
};

/// The InputError text of `f`, or "no error".
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

TEST_F(H5, HandleClosesWhatItOwnsOnceAndMovesOwnership) {
  init();
  const hid_t id = H5Screate(H5S_SCALAR);
  ASSERT_GE(id, 0);
  {
    Handle a(id, H5Sclose);
    EXPECT_TRUE(a.valid());
    EXPECT_GT(H5Iis_valid(id), 0);
    Handle b(std::move(a));
    EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): the moved-from state is the point
    EXPECT_EQ(b.get(), id);
    Handle c;
    c = std::move(b);
    EXPECT_FALSE(b.valid());        // NOLINT(bugprone-use-after-move)
    EXPECT_GT(H5Iis_valid(id), 0);  // moving closes nothing
  }
  EXPECT_LE(H5Iis_valid(id), 0);  // the last owner closed it

  // Assigning over a handle closes what it held; reset() reports a close that failed.
  const hid_t first = H5Screate(H5S_SCALAR);
  const hid_t second = H5Screate(H5S_SCALAR);
  Handle h(first, H5Sclose);
  h = Handle(second, H5Sclose);
  EXPECT_LE(H5Iis_valid(first), 0);
  EXPECT_GT(H5Iis_valid(second), 0);
  EXPECT_TRUE(h.reset());
  EXPECT_FALSE(h.valid());
  EXPECT_TRUE(h.reset());          // nothing left to close
  Handle stale(second, H5Sclose);  // already closed by h
  EXPECT_FALSE(stale.reset());
  EXPECT_EQ(H5Eget_num(H5E_DEFAULT), 0);  // reset() leaves no error for the next message
}

TEST_F(H5, CommitWritesTheWholeFileAtOnceAndItReadsBack) {
  for (const FileStorage storage : {FileStorage::kMemory, FileStorage::kDisk}) {
    const fs::path target = dir_ / "out.h5";
    fs::remove(target);
    {
      OutputFile out(target, storage);
      const Object root = out.root();
      const Object g = root.create_group("interface");
      const std::vector<double> z = {1.5, -2.25, 3.0, 4.0, 5.0, 6.5};
      g.write_dataset("z_mm", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, z.data(), {2, 3});
      g.write_strings("files", {"a.png", "b é.png"});
      root.write_string_attr("kind", "images");
      root.write_string_attr("ascii", "fixed", Object::StringKind::kAsciiFixed);
      const std::array<std::int64_t, 3> counts = {7, 8, 9};
      g.write_attr("counts", H5T_STD_I64LE, H5T_NATIVE_INT64, counts.data(), 3);
      // Before commit: nothing at the target (only the hidden temporary file).
      EXPECT_FALSE(fs::exists(target));
      ASSERT_EQ(entries().size(), 1u);
      EXPECT_EQ(entries()[0].front(), '.');
      out.commit();
    }
    ASSERT_TRUE(fs::exists(target));
    EXPECT_EQ(entries(), std::vector<std::string>{"out.h5"});  // the temporary file is gone

    InputFile in(target);
    const Object root = in.root();
    EXPECT_EQ(root.path(), "/");
    EXPECT_EQ(root.link_names(), std::vector<std::string>{"interface"});
    EXPECT_EQ(root.read_string_attr("kind"), "images");
    EXPECT_EQ(root.read_string_attr("ascii"), "fixed");
    EXPECT_EQ(root.read_string_attr("absent"), std::nullopt);
    const Object g = root.open_group("interface");
    EXPECT_EQ(g.path(), "/interface");
    EXPECT_TRUE(g.has("z_mm"));
    EXPECT_FALSE(g.has("x_mm"));
    EXPECT_EQ(g.link_names(), (std::vector<std::string>{"files", "z_mm"}));
    const Object z = g.open_dataset("z_mm");
    EXPECT_EQ(z.path(), "/interface/z_mm");
    EXPECT_EQ(z.dims(), (std::vector<hsize_t>{2, 3}));
    std::vector<double> back(6);
    z.read(H5T_NATIVE_DOUBLE, back.data());
    EXPECT_EQ(back, (std::vector<double>{1.5, -2.25, 3.0, 4.0, 5.0, 6.5}));
    EXPECT_EQ(g.open_dataset("files").dims(), std::vector<hsize_t>{2});
    ASSERT_TRUE(g.has_attr("counts"));
    EXPECT_EQ(g.attr_points("counts"), 3);
    std::array<std::int64_t, 3> counts{};
    g.read_attr("counts", H5T_NATIVE_INT64, counts.data());
    EXPECT_EQ(counts, (std::array<std::int64_t, 3>{7, 8, 9}));
  }
}

TEST_F(H5, AFileNeverCommittedLeavesNothing) {
  const fs::path target = dir_ / "never.h5";
  {
    OutputFile out(target);
    out.root().create_group("g");
    EXPECT_EQ(entries().size(), 1u);  // the temporary file exists while the file is written
  }
  EXPECT_TRUE(entries().empty());
  // An earlier file at the target stays as it was.
  { std::ofstream(target) << "old"; }
  { OutputFile out(target); }
  std::ifstream f(target);
  std::string text;
  f >> text;
  EXPECT_EQ(text, "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"never.h5"});
}

TEST_F(H5, AnUnwritableFolderIsReportedBeforeAnyWork) {
  const fs::path target = dir_ / "missing" / "out.h5";
  EXPECT_INPUT_ERROR(OutputFile{target},
                     target.string() + ": cannot create (No such file or directory)");
}

TEST_F(H5, ErrorsNameTheFileAndTheObject) {
  const fs::path target = dir_ / "r.h5";
  std::string twice;
  {
    OutputFile out(target);
    const Object g = out.root().create_group("fields");
    const double v = 1.0;
    g.write_dataset("p", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, {1});
    g.write_attr("n", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 1);
    // A second group of the same name: the file and the group are named.
    twice = message_of([&] { out.root().create_group("fields"); });
    EXPECT_TRUE(starts_with(twice, target.string() + ": cannot create group /fields (HDF5: "))
        << twice;
    out.commit();
  }
  InputFile in(target);
  const Object g = in.root().open_group("fields");
  const std::string no_dataset = message_of([&] { g.open_dataset("rho"); });
  EXPECT_TRUE(starts_with(no_dataset, target.string() + ": cannot open dataset /fields/rho ("))
      << no_dataset;
  const std::string no_group = message_of([&] { in.root().open_group("gas"); });
  EXPECT_TRUE(starts_with(no_group, target.string() + ": cannot open group /gas (")) << no_group;
  const std::string no_attr = message_of([&] {
    double x = 0;
    g.read_attr("missing", H5T_NATIVE_DOUBLE, &x);
  });
  EXPECT_TRUE(
      starts_with(no_attr, target.string() + ": cannot read attribute 'missing' of /fields ("))
      << no_attr;
  EXPECT_INPUT_ERROR(g.read_string_attr("n"),
                     target.string() + ":/fields: attribute 'n' is not a string");
  // Every message is one line, and the error stack is cleared for the next one.
  for (const std::string& m : {twice, no_dataset, no_group, no_attr})
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_EQ(H5Eget_num(H5E_DEFAULT), 0);
}

TEST_F(H5, InputFilesThatAreNotHdf5OrMissingSaySo) {
  const fs::path missing = dir_ / "absent.h5";
  const std::string m = message_of([&] { InputFile f(missing); });
  EXPECT_TRUE(starts_with(m, missing.string() + ": cannot open HDF5 file (")) << m;
  EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;

  const fs::path text = dir_ / "notes.h5";
  { std::ofstream(text) << "not an HDF5 file\n"; }
  const std::string t = message_of([&] { InputFile f(text); });
  EXPECT_TRUE(starts_with(t, text.string() + ": cannot open HDF5 file (HDF5: ")) << t;
}

}  // namespace
}  // namespace fingering::h5

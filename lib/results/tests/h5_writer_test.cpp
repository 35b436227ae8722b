// results::H5Writer / Group: what they write is read back with the HDF5 C API directly (not
// through our layer) and with h5py (results_h5py_check.py), the way report scripts read it;
// atomic commit; and the failure paths (full disk, file-size limit, missing folder), each one
// InputError line naming the file and the OS error, with nothing left behind.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/results/h5.hpp"

namespace fingering::results {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  Scratch() {
    std::string t = (fs::temp_directory_path() / "fingering_results_XXXXXX").string();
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

// The message of the InputError `f` throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- plain HDF5 C API readers (what any other program sees)

std::string read_vlen_string_attr(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  const hid_t t = H5Aget_type(a);
  EXPECT_EQ(H5Tget_class(t), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(t), 0) << name << " should be a variable-length string";
  EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8) << name;
  char* s = nullptr;
  H5Aread(a, t, &s);
  std::string out = s != nullptr ? s : "";
  H5free_memory(s);
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

template <class T>
T read_scalar_attr(hid_t obj, const char* name, hid_t mem_type, hid_t want_file_type) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  EXPECT_GT(H5Tequal(t, want_file_type), 0) << name;
  const hid_t sp = H5Aget_space(a);
  EXPECT_EQ(H5Sget_simple_extent_type(sp), H5S_SCALAR) << name;
  T v{};
  H5Aread(a, mem_type, &v);
  H5Sclose(sp);
  H5Tclose(t);
  H5Aclose(a);
  return v;
}

std::vector<hsize_t> dims_of(hid_t ds) {
  const hid_t sp = H5Dget_space(ds);
  std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  H5Sclose(sp);
  return d;
}

template <class T>
std::vector<T> read_dataset(hid_t file,
                            const char* path,
                            hid_t mem_type,
                            hid_t want_file_type,
                            std::vector<hsize_t> want_dims) {
  const hid_t ds = H5Dopen2(file, path, H5P_DEFAULT);
  EXPECT_GE(ds, 0) << path;
  const hid_t t = H5Dget_type(ds);
  EXPECT_GT(H5Tequal(t, want_file_type), 0) << path;
  H5Tclose(t);
  EXPECT_EQ(dims_of(ds), want_dims) << path;
  std::size_t n = 1;
  for (auto d : want_dims) n *= d;
  std::vector<T> out(n);
  if (n > 0) H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Dclose(ds);
  return out;
}

// ---- the constructed content: every kind of dataset and attribute the writer has

struct Content {
  std::vector<double> x{0.5, -1.25, 3e-300, 1e300, 0.0};
  std::vector<double> m23{1, 2, 3, 4, 5, 6};  // 2 x 3
  std::vector<double> a234 = [] {
    std::vector<double> v(24);
    std::iota(v.begin(), v.end(), -7.5);
    return v;
  }();
  std::vector<std::int64_t> i{-9000000000LL, 0, 7, 9000000000LL};
  std::vector<std::uint8_t> u23{0, 1, 255, 3, 4, 5};
  std::vector<std::uint8_t> images = [] {
    std::vector<std::uint8_t> v(3 * 4 * 5);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<std::uint8_t>(k * 7 % 256);
    return v;
  }();
  std::vector<std::string> strings{"grew", "", "no growth", "\xc2\xb5m (micro, UTF-8)"};
};

void write_content(const fs::path& target, const Content& c) {
  H5Writer w(target);
  const Group root = w.root();
  EXPECT_EQ(root.path(), "/");
  root.attr("format", std::string("fingering-results"));
  root.attr("format_version", std::int64_t{1});
  root.attr("pi", 3.141592653589793);
  const Group g = root.group("g");
  EXPECT_EQ(g.path(), "/g");
  g.write("x_mm", c.x, "mm", "column positions");
  g.write("m", c.m23, 2, 3, "1/s");
  g.write_array("a", c.a234, {2, 3, 4}, "Pa", "a 3D array");
  g.write("empty", std::vector<double>{}, "s");
  g.write("i", c.i, "counts");
  g.write("u", c.u23, 2, 3, "flags");
  g.write_array("images", c.images, {3, 4, 5}, "grey levels");
  g.write_strings("names", c.strings, "statuses");
  const Group sub = g.group("sub");
  EXPECT_EQ(sub.path(), "/g/sub");
  sub.attr("note", std::string("nested"));
  EXPECT_FALSE(fs::exists(target)) << "nothing at the target before commit()";
  w.commit();
}

TEST(ResultsH5, WhatIsWrittenReadsBackWithTheCApi) {
  Scratch dir;
  const auto target = dir.path / "r.h5";
  const Content c;
  write_content(target, c);
  ASSERT_TRUE(fs::exists(target));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"r.h5"}) << "no temporary file left";

  const hid_t f = H5Fopen(target.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(read_vlen_string_attr(f, "format"), "fingering-results");
  EXPECT_EQ(read_scalar_attr<std::int64_t>(f, "format_version", H5T_NATIVE_INT64, H5T_STD_I64LE),
            1);
  EXPECT_EQ(read_scalar_attr<double>(f, "pi", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE),
            3.141592653589793);

  EXPECT_EQ(read_dataset<double>(f, "/g/x_mm", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {5}), c.x);
  EXPECT_EQ(read_dataset<double>(f, "/g/m", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2, 3}), c.m23);
  EXPECT_EQ(read_dataset<double>(f, "/g/a", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2, 3, 4}), c.a234);
  EXPECT_TRUE(read_dataset<double>(f, "/g/empty", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {0}).empty());
  EXPECT_EQ(read_dataset<std::int64_t>(f, "/g/i", H5T_NATIVE_INT64, H5T_STD_I64LE, {4}), c.i);
  EXPECT_EQ(read_dataset<std::uint8_t>(f, "/g/u", H5T_NATIVE_UINT8, H5T_STD_U8LE, {2, 3}), c.u23);
  EXPECT_EQ(read_dataset<std::uint8_t>(f, "/g/images", H5T_NATIVE_UINT8, H5T_STD_U8LE, {3, 4, 5}),
            c.images);

  // Units and descriptions: present exactly where given.
  const struct {
    const char* path;
    const char* units;
    const char* description;
  } described[] = {{"/g/x_mm", "mm", "column positions"},
                   {"/g/m", "1/s", nullptr},
                   {"/g/a", "Pa", "a 3D array"},
                   {"/g/empty", "s", nullptr},
                   {"/g/i", nullptr, "counts"},
                   {"/g/u", nullptr, "flags"},
                   {"/g/images", nullptr, "grey levels"},
                   {"/g/names", nullptr, "statuses"}};
  for (const auto& d : described) {
    const hid_t ds = H5Dopen2(f, d.path, H5P_DEFAULT);
    ASSERT_GE(ds, 0) << d.path;
    EXPECT_EQ(H5Aexists(ds, "units") > 0, d.units != nullptr) << d.path;
    if (d.units != nullptr) {
      EXPECT_EQ(read_vlen_string_attr(ds, "units"), d.units) << d.path;
    }
    EXPECT_EQ(H5Aexists(ds, "description") > 0, d.description != nullptr) << d.path;
    if (d.description != nullptr) {
      EXPECT_EQ(read_vlen_string_attr(ds, "description"), d.description) << d.path;
    }
    H5Dclose(ds);
  }

  // uint8 stacks are chunked (one image per chunk) and deflated.
  {
    const hid_t ds = H5Dopen2(f, "/g/images", H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(ds);
    EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
    hsize_t chunk[3] = {0, 0, 0};
    EXPECT_EQ(H5Pget_chunk(dcpl, 3, chunk), 3);
    EXPECT_EQ(chunk[0], 1u);
    EXPECT_EQ(chunk[1], 4u);
    EXPECT_EQ(chunk[2], 5u);
    ASSERT_EQ(H5Pget_nfilters(dcpl), 1);
    unsigned flags = 0;
    std::size_t n = 1;
    unsigned level = 0;
    EXPECT_EQ(H5Pget_filter2(dcpl, 0, &flags, &n, &level, 0, nullptr, nullptr), H5Z_FILTER_DEFLATE);
    EXPECT_EQ(level, 4u);
    H5Pclose(dcpl);
    H5Dclose(ds);
  }

  // Strings: variable-length UTF-8, in order, the empty one included.
  {
    const hid_t ds = H5Dopen2(f, "/g/names", H5P_DEFAULT);
    const hid_t t = H5Dget_type(ds);
    EXPECT_GT(H5Tis_variable_str(t), 0);
    EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8);
    EXPECT_EQ(dims_of(ds), std::vector<hsize_t>{4});
    std::vector<char*> ptrs(4, nullptr);
    H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(std::string(ptrs[k] != nullptr ? ptrs[k] : "<null>"), c.strings[k]);
    }
    const hid_t sp = H5Dget_space(ds);
    H5Dvlen_reclaim(t, sp, H5P_DEFAULT, ptrs.data());
    H5Sclose(sp);
    H5Tclose(t);
    H5Dclose(ds);
  }
  const hid_t sub = H5Gopen2(f, "/g/sub", H5P_DEFAULT);
  ASSERT_GE(sub, 0);
  EXPECT_EQ(read_vlen_string_attr(sub, "note"), "nested");
  H5Gclose(sub);
  EXPECT_EQ(H5Fget_obj_count(f, H5F_OBJ_ALL), 1) << "only the file itself is open";
  H5Fclose(f);
}

TEST(ResultsH5, WhatIsWrittenReadsBackWithH5py) {
  Scratch dir;
  const auto target = dir.path / "r.h5";
  const Content c;
  write_content(target, c);
  const std::string cmd = std::string(FINGERING_PYTHON) + " " + FINGERING_RESULTS_H5PY_CHECK + " " +
                          target.string() + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = ::pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_NE(out.find("ok"), std::string::npos) << out;
}

TEST(ResultsH5, AbortedWriterLeavesNothing) {
  Scratch dir;
  const auto target = dir.path / "r.h5";
  {
    H5Writer w(target);
    w.root().group("g").write("x", std::vector<double>{1, 2, 3}, "m");
    // The temporary file exists while writing: hidden, beside the target.
    const auto names = dir.entries();
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0].rfind(".r.h5.tmp-", 0), 0u) << names[0];
  }  // no commit
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ResultsH5, Hdf5FailureNamesFileAndObjectAndLeavesNothing) {
  Scratch dir;
  const auto target = dir.path / "r.h5";
  std::string msg;
  {
    H5Writer w(target);
    const Group g = w.root().group("g");
    g.write("x", std::vector<double>{1}, "m");
    msg = error_of([&] { g.write("x", std::vector<double>{2}, "m"); });
    g.attr("a", 1.0);
    const std::string attr_msg = error_of([&] { g.attr("a", 2.0); });
    EXPECT_EQ(attr_msg.rfind(target.string() + ": cannot write attribute 'a' of /g (HDF5: ", 0), 0u)
        << attr_msg;
  }
  EXPECT_EQ(msg.rfind(target.string() + ": cannot create dataset /g/x (HDF5: ", 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ResultsH5, MissingFolderIsOneLineBeforeAnyWork) {
  Scratch dir;
  const auto target = dir.path / "missing" / "r.h5";
  EXPECT_EQ(error_of([&] { H5Writer w(target); }),
            target.string() + ": cannot create (No such file or directory)");
  EXPECT_EQ(error_of([&] { H5Writer w("/proc/fingering-test.h5"); }),
            "/proc/fingering-test.h5: cannot create (No such file or directory)");
  EXPECT_TRUE(dir.entries().empty());
}

// About 1.6 MB of doubles: more than the tiny file systems and limits below allow.
void write_big(const fs::path& target) {
  H5Writer w(target);
  const Group g = w.root().group("big");
  std::vector<double> v(200000);
  std::iota(v.begin(), v.end(), 0.0);
  g.write("values", v, "m");
  w.commit();
}

TEST(ResultsH5, FullDiskIsOneLineAndLeavesNothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  Scratch dir;
  const auto mnt = dir.path / "tiny";
  fs::create_directory(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=150k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here";
  }
  const auto target = mnt / "r.h5";
  const std::string msg = error_of([&] { write_big(target); });
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(mnt)) left.push_back(e.path().filename());
  ::umount(mnt.c_str());
  EXPECT_EQ(msg, target.string() + ": cannot write (No space left on device)");
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(ResultsH5, FileSizeLimitIsOneLineExitTwoAndLeavesNothing) {
  Scratch dir;
  const auto target = dir.path / "r.h5";
  const auto err = dir.path / "stderr.txt";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child: what `fingering` does (SIGXFSZ ignored, error on stderr, exit 2), under a
    // 100 KB file-size limit. exit() (not _exit) so that HDF5's exit-time cleanup runs too.
    std::freopen(err.c_str(), "w", stderr);
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{100 * 1024, 100 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      write_big(target);
    } catch (const InputError& e) {
      std::fprintf(stderr, "fingering: error: %s\n", e.what());
      std::fflush(stderr);
      std::exit(2);
    }
    std::exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "fingering: error: " + target.string() + ": cannot write (File too large)\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"stderr.txt"});
}

}  // namespace
}  // namespace fingering::results

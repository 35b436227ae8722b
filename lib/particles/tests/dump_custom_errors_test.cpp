// dump custom reader: every error path, each message naming file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "dump_truth.hpp"
#include "fingering/core/error.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;
using namespace dump_truth;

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

// Inputs the fuzzer found (tests/fuzz/regressions/dump_custom/, replayed by scripts/fuzz.sh too):
// each must end in InputError or read through, as the fuzz target reads it (4 KiB blocks, so
// headers straddle refills). box-bounds-after-refill: the header's item name pointed into the
// reader's buffer, which reading the item's value lines refilled (use after free under ASan).
TEST(DumpCustomErrors, FuzzerRegressionsEndInInputErrorOrReadThrough) {
  const std::filesystem::path dir =
      std::filesystem::path(FINGERING_SOURCE_DIR) / "tests/fuzz/regressions/dump_custom";
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    DumpCustomOptions options;
    options.timestep_s = 1e-5;
    options.block_bytes = 4096;
    try {
      DumpCustomReader reader(entry.path(), options);
      Snapshot s;
      while (reader.next(s)) {
      }
    } catch (const InputError&) {
    }
  }
  EXPECT_GE(files, 1u);
}

}  // namespace
}  // namespace fingering::particles

// Compressed dumps (gzip, zstd: recognised by content) read as their plain text, every way the
// compressed data can be broken, and the LAMMPS unit styles (unit_style, ITEM: UNITS checks).
#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/dump_local.hpp"
#include "fingering/particles/format.hpp"
#include "line_reader.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One gzip member (zlib's deflate with the gzip wrapper, as gzip(1) writes).
std::string gzip(const std::string& text) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::string zstd(const std::string& text) {
  std::string out(ZSTD_compressBound(text.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), text.data(), text.size(), 3);
  EXPECT_FALSE(ZSTD_isError(n));
  out.resize(n);
  return out;
}

void expect_same(const std::vector<Snapshot>& a, const std::vector<Snapshot>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].step, b[k].step);
    EXPECT_EQ(a[k].id, b[k].id);
    EXPECT_EQ(a[k].type, b[k].type);
    ASSERT_EQ(a[k].position_m.size(), b[k].position_m.size());
    for (std::size_t i = 0; i < a[k].position_m.size(); ++i) {
      EXPECT_EQ(a[k].position_m[i], b[k].position_m[i]);
      EXPECT_EQ(a[k].radius_m[i], b[k].radius_m[i]);
    }
  }
}

TEST(CompressedDump, GzipAndZstdReadAsThePlainFile) {
  ScratchDir dir;
  const auto plain = testing::samples() / "dump.vibrated.txt";
  const std::string text = slurp(plain);
  const auto expected = read_dump_custom(plain);
  ASSERT_GT(expected.size(), 1u);
  // Names say nothing: detection is by content.
  const auto gz = dir.write("a.txt", gzip(text));
  const auto zs = dir.write("b.dump", zstd(text));
  EXPECT_EQ(detail::compression_of(gz), detail::Compression::kGzip);
  EXPECT_EQ(detail::compression_of(zs), detail::Compression::kZstd);
  EXPECT_EQ(detail::compression_of(plain), detail::Compression::kNone);
  EXPECT_EQ(detect_format(gz), ParticleFormat::kDumpCustom);
  EXPECT_EQ(detect_format(zs), ParticleFormat::kDumpCustom);
  // Small blocks: many refills across the decompressor's output boundaries.
  DumpCustomOptions small;
  small.block_bytes = 4096;
  expect_same(read_dump_custom(gz, small), expected);
  expect_same(read_dump_custom(zs), expected);
  // Error lines count lines of the decompressed text.
  std::string broken = text;
  broken.replace(broken.find("ITEM: ATOMS"), 11, "ITEM: ATOMZ");
  const auto bad = dir.write("bad.gz", gzip(broken));
  expect_input_error([&] { read_dump_custom(bad); }, {bad.string() + ":9:", "ATOMZ"});
}

TEST(CompressedDump, ConcatenatedGzipMembersAreOneStream) {
  ScratchDir dir;
  const std::string text = slurp(testing::samples() / "dump.vibrated.txt");
  const std::size_t second = text.find("ITEM: TIMESTEP", 1);
  ASSERT_NE(second, std::string::npos);
  const auto whole = dir.write("whole.txt", text);
  // `cat a.gz b.gz > ab.gz`, and the cut inside the first snapshot's lines too.
  const auto cat = dir.write("ab.gz", gzip(text.substr(0, second)) + gzip(text.substr(second)));
  const auto mid =
      dir.write("mid.gz", gzip(text.substr(0, second / 2)) + gzip(text.substr(second / 2)));
  expect_same(read_dump_custom(cat), read_dump_custom(whole));
  expect_same(read_dump_custom(mid), read_dump_custom(whole));
}

TEST(CompressedDump, DumpLocalGzip) {
  ScratchDir dir;
  const auto plain = testing::samples() / "pair.vibrated.local";
  const auto gz = dir.write("pair", gzip(slurp(plain)));
  EXPECT_EQ(detect_format(gz), ParticleFormat::kDumpLocal);
  DumpLocalOptions o;
  o.layout = ContactLayout::from_keywords("pos id force", ContactKind::kPair);
  const auto a = read_dump_local(plain, o);
  const auto b = read_dump_local(gz, o);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.back().id_i, b.back().id_i);
  EXPECT_EQ(a.back().id_j, b.back().id_j);
  EXPECT_EQ(a.back().force_on_i_n, b.back().force_on_i_n);
}

TEST(CompressedDump, TruncatedOrCorruptDataIsOneLineError) {
  ScratchDir dir;
  const std::string text = slurp(testing::samples() / "dump.vibrated.txt");
  const std::string gz = gzip(text);
  const std::string zs = zstd(text);
  const auto cut_gz = dir.write("cut.gz", gz.substr(0, gz.size() / 2));
  expect_input_error([&] { read_dump_custom(cut_gz); },
                     {cut_gz.string() + ": truncated gzip data"});
  // Only the 8-byte trailer (CRC-32, length) missing.
  const auto no_trailer = dir.write("trailer.gz", gz.substr(0, gz.size() - 4));
  expect_input_error([&] { read_dump_custom(no_trailer); },
                     {no_trailer.string() + ": truncated gzip data"});
  std::string flipped = gz;
  flipped[gz.size() - 6] = static_cast<char>(flipped[gz.size() - 6] ^ 0x55);  // the CRC-32
  const auto bad_crc = dir.write("crc.gz", flipped);
  expect_input_error([&] { read_dump_custom(bad_crc); },
                     {bad_crc.string() + ": corrupt gzip data", "check"});
  const auto cut_zs = dir.write("cut.zst", zs.substr(0, zs.size() / 2));
  expect_input_error([&] { read_dump_custom(cut_zs); },
                     {cut_zs.string() + ": truncated zstd data"});
  // Junk after a complete gzip member is not another member.
  const auto junk = dir.write("junk.gz", gz + "not gzip");
  expect_input_error([&] { read_dump_custom(junk); }, {junk.string() + ": corrupt gzip data"});
  // Compressed, but not a dump inside.
  const auto other = dir.write("other.gz", gzip("hello\nworld\n"));
  expect_input_error([&] { (void)detect_format(other); },
                     {other.string() + ": not a particle file", "gzip-compressed"});
  // Just the magic bytes.
  const auto magic = dir.write("magic.gz", std::string("\x1f\x8b", 2));
  expect_input_error([&] { (void)detect_format(magic); }, {magic.string() + ": truncated gzip"});
}

TEST(CompressedDump, GarbageCountIsBoundedByTheExpansionOfTheFormat) {
  ScratchDir dir;
  // 10^12 atoms cannot come out of a few hundred compressed bytes (deflate expands <= 1032x).
  const auto gz = dir.write(
      "huge.gz",
      gzip("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000\nITEM: BOX BOUNDS pp pp ff\n"
           "0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n"));
  expect_input_error([&] { read_dump_custom(gz); }, {gz.string() + ":4:", "cannot fit"});
}

TEST(UnitStyle, FixedStylesHaveTheirSiSize) {
  const UnitScale cgs = unit_style("cgs", "--units");
  EXPECT_EQ(cgs.length_m, 1e-2);
  EXPECT_EQ(cgs.mass_kg, 1e-3);
  EXPECT_EQ(cgs.time_s, 1.0);
  EXPECT_EQ(cgs.style, "cgs");
  EXPECT_TRUE(unit_style("si", "u").is_identity());
  const UnitScale real = unit_style("real", "u");
  EXPECT_EQ(real.length_m, 1e-10);
  EXPECT_EQ(real.time_s, 1e-15);
  // One atom of 1 g/mol: 1.66053906660e-27 kg (CODATA 2018 atomic mass constant).
  EXPECT_NEAR(real.mass_kg, 1.66053906660e-27, 1e-36);
  EXPECT_EQ(unit_style("metal", "u").time_s, 1e-12);
  EXPECT_NEAR(unit_style("electron", "u").length_m, 0.529177210903e-10, 1e-21);
  const UnitScale micro = unit_style("micro", "u");
  EXPECT_EQ(micro.length_m, 1e-6);
  EXPECT_EQ(micro.mass_kg, 1e-15);
  EXPECT_EQ(micro.time_s, 1e-6);
  const UnitScale nano = unit_style("nano", "u");
  EXPECT_EQ(nano.length_m, 1e-9);
  EXPECT_EQ(nano.mass_kg, 1e-21);
  EXPECT_EQ(nano.time_s, 1e-9);
  EXPECT_EQ(unit_styles().size(), 7u);
  for (const auto& s : unit_styles()) EXPECT_EQ(unit_style(s, "u").style, s);
  expect_input_error([] { (void)unit_style("lj", "--units"); },
                     {"--units: 'lj' units are reduced", "no fixed size in SI"});
  expect_input_error([] { (void)unit_style("imperial", "--units"); },
                     {"--units: unknown LAMMPS unit style 'imperial'", "si, cgs, real"});
}

const char* kCgsDump =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 4\n0 0.6\n0 10\n"
    "ITEM: ATOMS id type x y z vx vy vz radius mass\n"
    "1 1 1.5 0.3 2.0 10 0 -5 0.05 0.0013\n"
    "2 2 2.5 0.3 2.1 0 0 0 0.05 0.0031\n";

TEST(UnitStyle, CgsDumpReadWithTheStyleGivesSi) {
  ScratchDir dir;
  DumpCustomOptions o;
  o.units = unit_style("cgs", "--units");
  o.timestep_s = 1e-5;
  const auto s = read_dump_custom(dir.write("cgs.dump", kCgsDump), o).at(0);
  EXPECT_DOUBLE_EQ(s.position_m[0].x(), 0.015);
  EXPECT_DOUBLE_EQ(s.position_m[1].z(), 0.021);
  EXPECT_DOUBLE_EQ(s.velocity_m_per_s[0].x(), 0.1);
  EXPECT_DOUBLE_EQ(s.velocity_m_per_s[0].z(), -0.05);
  EXPECT_DOUBLE_EQ(s.radius_m[0], 5e-4);
  EXPECT_DOUBLE_EQ(s.mass_kg[1], 3.1e-6);
  EXPECT_DOUBLE_EQ(s.box.hi.z(), 0.1);
  EXPECT_DOUBLE_EQ(s.time_s, 1e-3);  // dt is SI already
}

TEST(UnitStyle, ItemUnitsMustAgreeWithTheGivenStyle) {
  ScratchDir dir;
  const auto said_cgs = dir.write("said.dump", std::string("ITEM: UNITS\ncgs\n") + kCgsDump);
  DumpCustomOptions cgs;
  cgs.units = unit_style("cgs", "--units");
  EXPECT_DOUBLE_EQ(read_dump_custom(said_cgs, cgs).at(0).position_m[0].x(), 0.015);
  DumpCustomOptions si;
  si.units = unit_style("si", "--units");
  expect_input_error(
      [&] { read_dump_custom(said_cgs, si); },
      {said_cgs.string() + ":2:", "dump written with 'units cgs' but read as 'units si'"});
  DumpCustomOptions metal;
  metal.units = unit_style("metal", "--units");
  expect_input_error([&] { read_dump_custom(said_cgs, metal); },
                     {"'units cgs' but read as 'units metal'"});
  // Without a style the old rule holds: anything but si needs a scale.
  expect_input_error([&] { read_dump_custom(said_cgs); }, {said_cgs.string() + ":2:", "units cgs"});
  const auto said_si = dir.write("si.dump", std::string("ITEM: UNITS\nsi\n") + kCgsDump);
  expect_input_error([&] { read_dump_custom(said_si, cgs); },
                     {"'units si' but read as 'units cgs'"});
  EXPECT_NO_THROW(read_dump_custom(said_si, si));
}

}  // namespace
}  // namespace fingering::particles

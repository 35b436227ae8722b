// dump local reader (compute pair/gran/local, wall/gran/local): layouts, mapping by c_ID[k],
// matching by ids, and the error paths.
#include "fingering/particles/dump_local.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>

#include "fingering/particles/checks.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::expect_input_error;
using testing::ScratchDir;

DumpLocalOptions layout(std::string_view keywords,
                        ContactKind kind = ContactKind::kPair,
                        int history = 3) {
  DumpLocalOptions o;
  o.layout = ContactLayout::from_keywords(keywords, kind, history);
  return o;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

TEST(ContactLayout, OffsetsFollowLiggghtsOrderNotKeywordOrder) {
  const auto a = ContactLayout::from_keywords("pos id force");
  EXPECT_EQ(a.pos, 0);
  EXPECT_EQ(a.id, 6);
  EXPECT_EQ(a.force, 9);
  EXPECT_EQ(a.vel, -1);
  EXPECT_EQ(a.columns, 12);
  const auto b = ContactLayout::from_keywords("force,id , pos");
  EXPECT_EQ(b.pos, a.pos);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.force, a.force);
  EXPECT_EQ(b.columns, 12);
  const auto d = ContactLayout::from_keywords("");  // the compute's defaults
  EXPECT_EQ(d.pos, 0);
  EXPECT_EQ(d.vel, 6);
  EXPECT_EQ(d.id, 12);
  EXPECT_EQ(d.force, 15);
  EXPECT_EQ(d.torque, 18);
  EXPECT_EQ(d.history, 21);
  EXPECT_EQ(d.contact_area, 24);
  EXPECT_EQ(d.columns, 25);
  EXPECT_EQ(ContactLayout::from_keywords("", ContactKind::kPair, 0).columns, 22);
  const auto all = ContactLayout::from_keywords(
      "heatFlux ms_id contactPoint delta contactArea history torque_tangential torque_normal "
      "torque "
      "force_tangential force_normal force id vel pos");
  EXPECT_EQ(all.force_normal, 18);
  EXPECT_EQ(all.force_tangential, 21);
  EXPECT_EQ(all.torque, 24);
  EXPECT_EQ(all.history, 33);
  EXPECT_EQ(all.contact_area, 36);
  EXPECT_EQ(all.delta, 37);
  EXPECT_EQ(all.contact_point, 38);
  EXPECT_EQ(all.ms_id, 41);
  EXPECT_EQ(all.heat_flux, 43);  // always the last column
  EXPECT_EQ(all.columns, 44);
  EXPECT_EQ(a.describe(), "pair: pos c1-6, id c7-9, force c10-12");
  expect_input_error([] { (void)ContactLayout::from_keywords("pos forces"); },
                     {"'forces'", "expected some of"});
  expect_input_error([] { (void)ContactLayout::from_keywords("", ContactKind::kPair, -1); },
                     {"history"});
}

// A pair dump with "pos id force" from known contacts, rows in a given order.
struct PairTruth {
  std::vector<std::int64_t> i, j;
  std::vector<Eigen::Vector3d> xi, xj, f;
  std::vector<int> periodic;
};

PairTruth make_pairs(std::size_t n, unsigned seed) {
  PairTruth t;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    t.i.push_back(static_cast<std::int64_t>(1 + rng() % 50));
    t.j.push_back(static_cast<std::int64_t>(51 + rng() % 50));
    t.xi.emplace_back(u(rng), u(rng), u(rng));
    t.xj.emplace_back(u(rng), u(rng), u(rng));
    t.f.emplace_back(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    t.periodic.push_back(u(rng) < 0.2 ? 1 : 0);
  }
  return t;
}

std::string pair_block(const PairTruth& t,
                       std::int64_t step,
                       const std::vector<std::size_t>& order,
                       const std::string& compute = "cpgl") {
  std::ostringstream o;
  o << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ENTRIES\n"
    << order.size() << "\nITEM: BOX BOUNDS ff pp ff\n0 1\n0 1\n0 1\nITEM: ENTRIES";
  for (int k = 1; k <= 12; ++k) o << " c_" << compute << "[" << k << "]";
  o << " \n";
  for (std::size_t r : order) {
    for (int a = 0; a < 3; ++a) o << num(t.xi[r][a]) << " ";
    for (int a = 0; a < 3; ++a) o << num(t.xj[r][a]) << " ";
    o << t.i[r] << " " << t.j[r] << " " << t.periodic[r] << " ";
    for (int a = 0; a < 3; ++a) o << num(t.f[r][a]) << " ";
    o << "\n";
  }
  return o.str();
}

TEST(DumpLocal, PairRowsWithPositionsIdsForces) {
  ScratchDir dir;
  const PairTruth t = make_pairs(30, 1);
  std::vector<std::size_t> fwd(30), rev(30);
  for (std::size_t k = 0; k < 30; ++k) {
    fwd[k] = k;
    rev[k] = 29 - k;
  }
  const auto path = dir.write("pairs.local", pair_block(t, 100, fwd) + pair_block(t, 200, rev));
  DumpLocalReader reader(path, layout("pos id force"));
  Contacts a, b;
  ASSERT_TRUE(reader.next(a));
  ASSERT_TRUE(reader.next(b));
  Contacts extra;
  EXPECT_FALSE(reader.next(extra));
  EXPECT_EQ(reader.count(), 2u);
  EXPECT_EQ(a.step, 100);
  EXPECT_EQ(b.step, 200);
  ASSERT_EQ(a.size(), 30u);
  EXPECT_TRUE(a.has_positions());
  EXPECT_FALSE(a.has_contact_points());
  EXPECT_TRUE(a.box.periodic[1]);
  EXPECT_EQ(a.source, path.string() + ":1");
  EXPECT_EQ(a.first_row_line, 10);
  for (std::size_t k = 0; k < 30; ++k) {
    EXPECT_EQ(a.id_i[k], t.i[k]);
    EXPECT_EQ(a.id_j[k], t.j[k]);
    EXPECT_EQ(a.force_on_i_n[k], t.f[k]);
    EXPECT_EQ(a.position_i_m[k], t.xi[k]);
    EXPECT_EQ(a.position_j_m[k], t.xj[k]);
    EXPECT_EQ(a.periodic[k], t.periodic[k]);
  }
  // Rows change order between steps; the canonical order makes them comparable.
  EXPECT_NE(a.id_i, b.id_i);
  normalize_contacts(a);
  normalize_contacts(b);
  EXPECT_EQ(a.id_i, b.id_i);
  EXPECT_EQ(a.id_j, b.id_j);
  EXPECT_EQ(a.force_on_i_n, b.force_on_i_n);
  EXPECT_TRUE(std::is_sorted(a.id_i.begin(), a.id_i.end()));
}

TEST(DumpLocal, NormalizeFlipsPairsSoThatIdIIsSmaller) {
  Contacts c;
  c.id_i = {9, 2, 5};
  c.id_j = {3, 7, Contacts::kWallId};
  c.force_on_i_n = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  c.position_i_m = {{9, 9, 9}, {2, 2, 2}, {5, 5, 5}};
  c.position_j_m = {{3, 3, 3}, {7, 7, 7}, {0, 0, 0}};
  normalize_contacts(c);
  EXPECT_EQ(c.id_i, (std::vector<std::int64_t>{2, 3, 5}));
  EXPECT_EQ(c.id_j, (std::vector<std::int64_t>{7, 9, Contacts::kWallId}));
  EXPECT_EQ(c.force_on_i_n[1],
            Eigen::Vector3d(-1, -2, -3));  // force on 3 by 9 = -(force on 9 by 3)
  EXPECT_EQ(c.position_i_m[1], Eigen::Vector3d(3, 3, 3));
  EXPECT_EQ(c.force_on_i_n[2], Eigen::Vector3d(7, 8, 9));  // wall rows are not flipped
}

TEST(DumpLocal, ColumnsAreFoundByTheirIndexNotTheirPlace) {
  ScratchDir dir;
  // Only id and force of a "pos id force" compute were dumped, shuffled, plus another compute.
  const std::string text =
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ENTRIES c_c[12] c_other[1] c_c[8] c_c[7] c_c[10] c_c[9] c_c[11]\n"
      "0.3 99 4 3 0.1 0 0.2\n"
      "-3 98 2 1 -1 1 -2\n";
  const auto c = read_dump_local(dir.write("subset.local", text), layout("pos id force"))[0];
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.id_i, (std::vector<std::int64_t>{3, 1}));
  EXPECT_EQ(c.id_j, (std::vector<std::int64_t>{4, 2}));
  EXPECT_EQ(c.force_on_i_n[0], Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(c.force_on_i_n[1], Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(c.periodic, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_FALSE(c.has_positions());
}

TEST(DumpLocal, WallRowsDefaultLayout) {
  ScratchDir dir;
  // Default layout, 25 columns: pos = (contact point, particle), vel, id = (mesh, tri, particle),
  // force, torque, history(3), contactArea.
  std::ostringstream o;
  o << "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS ff pp ff\n0 1\n0 1\n0 "
       "1\nITEM: ENTRIES";
  for (int k = 1; k <= 25; ++k) o << " c_w[" << k << "]";
  o << "\n";
  o << "0.1 0.2 0 0.1 0.2 0.0005 0 0 0 1 2 3 0 5 17 0.01 0.02 0.3 0 0 0 0 0 0 1e-8\n";
  o << "0 0.3 0.004 0.0006 0.3 0.004 0 0 0 4 5 6 1 3 23 0.5 -0.01 0.02 0 0 0 0 0 0 1e-8\n";
  const auto c =
      read_dump_local(dir.write("wall.local", o.str()), layout("", ContactKind::kWall))[0];
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.id_i, (std::vector<std::int64_t>{17, 23}));
  EXPECT_EQ(c.id_j, (std::vector<std::int64_t>{Contacts::kWallId, Contacts::kWallId}));
  EXPECT_EQ(c.wall_mesh_id, (std::vector<int>{0, 1}));
  EXPECT_EQ(c.contact_point_m[0], Eigen::Vector3d(0.1, 0.2, 0.0));
  EXPECT_EQ(c.position_i_m[1], Eigen::Vector3d(0.0006, 0.3, 0.004));
  EXPECT_EQ(c.force_on_i_n[0], Eigen::Vector3d(0.01, 0.02, 0.3));
  EXPECT_TRUE(c.position_j_m.empty());
  EXPECT_TRUE(c.periodic.empty());
  // The same file read as pair contacts with the wrong kind would name "ids" 0 and 5: the
  // snapshot check catches it.
}

TEST(DumpLocal, MatchContactsToSnapshotByIds) {
  Snapshot s;
  s.step = 3;
  s.source = "snap:1";
  s.id = {10, 30, 20, 40};
  s.position_m.assign(4, Eigen::Vector3d::Zero());
  Contacts c;
  c.step = 3;
  c.id_i = {20, 40, 30};
  c.id_j = {10, Contacts::kWallId, 20};
  c.force_on_i_n.assign(3, Eigen::Vector3d::Zero());
  const auto m = match_contacts(c, s);
  EXPECT_EQ(m.i, (std::vector<std::size_t>{2, 3, 1}));
  EXPECT_EQ(m.j, (std::vector<std::int64_t>{0, -1, 2}));
  c.path = "pairs.local";
  c.first_row_line = 10;
  c.id_j[2] = 99;
  c.id_i[0] = 77;
  expect_input_error(
      [&] { check_contacts(c, s); },
      {"pairs.local:10:", "particle id 77", "not in the snapshot snap:1", "1 more rows"});
  c.id_i[0] = 20;
  c.id_j[2] = 20;
  c.step = 4;
  expect_input_error([&] { check_contacts(c, s); }, {"step 4", "step 3"});
  EXPECT_NO_THROW(check_contacts(c, s, false));
}

// ------------------------------------------------------------------ errors

struct BadLocal {
  ScratchDir dir;
  PairTruth t = make_pairs(4, 7);
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    std::istringstream in(pair_block(t, 10, {0, 1, 2, 3}));
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;  // 1..9 header, 10..13 rows
  }
  static std::string join(const std::vector<std::string>& ls) {
    std::string s;
    for (const auto& l : ls) s += l + "\n";
    return s;
  }
};

TEST(DumpLocalErrors, LayoutDoesNotFitTheDump) {
  BadLocal b;
  const auto p = b.dir.write("p.local", BadLocal::join(b.lines()));
  // Default layout (25 columns) on a 12-column dump.
  expect_input_error([&] { read_dump_local(p); },
                     {p.string() + ":9:", "12 columns", "layout has 25", "keywords"});
  // A layout without id, or without force.
  expect_input_error([&] { read_dump_local(p, layout("pos force")); },
                     {p.string() + ":9:", "no 'id' group"});
  expect_input_error([&] { read_dump_local(p, layout("pos id")); },
                     {p.string() + ":9:", "no 'force' group"});
  expect_input_error([&] { read_dump_local(p, layout("id force")); },
                     {p.string() + ":9:", "c_cpgl[7] lies beyond the layout's 6"});
  // The force columns were not dumped.
  auto ls = b.lines();
  ls[8] =
      "ITEM: ENTRIES c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] c_cpgl[5] c_cpgl[6] c_cpgl[7] "
      "c_cpgl[8] c_cpgl[9] "
      "c_cpgl[12]";
  for (std::size_t r = 9; r < ls.size(); ++r) ls[r] = "0 0 0 0 0 0 1 2 0 0.5";
  const auto q = b.dir.write("noforce.local", BadLocal::join(ls));
  expect_input_error([&] { read_dump_local(q, layout("pos id force")); },
                     {q.string() + ":9:", "no column c_cpgl[10]", "force"});
  // Some but not all position columns: an error rather than a silent half.
  ls[8] = "ITEM: ENTRIES c_cpgl[1] c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] c_cpgl[12]";
  for (std::size_t r = 9; r < ls.size(); ++r) ls[r] = "0 1 2 0 0.5 0.5 0.5";
  const auto r = b.dir.write("halfpos.local", BadLocal::join(ls));
  expect_input_error([&] { read_dump_local(r, layout("pos id force")); },
                     {r.string() + ":9:", "no column c_cpgl[4]", "position of j"});
}

TEST(DumpLocalErrors, RowsTruncatedNanCountsTokens) {
  BadLocal b;
  const auto opt = layout("pos id force");
  auto ls = b.lines();
  auto a = ls;
  a.resize(11);
  const auto p = b.dir.write("trunc.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(p, opt); },
                     {p.string() + ":12:", "2 of 4 entry lines", "truncated"});
  a = ls;
  a[10] = "0 0 0 0 0 0 1 2 0 0.1 NaN 0.3";
  const auto q = b.dir.write("nan.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(q, opt); },
                     {q.string() + ":11:", "c_cpgl[11]", "NaN or inf"});
  a[10] = "0 0 0 0 0 0 1 2 0 0.1 abc 0.3";
  const auto r = b.dir.write("abc.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(r, opt); },
                     {r.string() + ":11:", "expected a number", "'abc'"});
  a[10] = "0 0 0 0 0 0 1 2.5 0 0.1 0.2 0.3";
  const auto s = b.dir.write("frac.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(s, opt); },
                     {s.string() + ":11:", "c_cpgl[8]", "integer"});
  a[10] = "0 0 0 0 0 0 1.23457e+06 2 0 0.1 0.2 0.3";
  const auto u = b.dir.write("g.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(u, opt); }, {u.string() + ":11:", "rounded by %g"});
  a[10] = "0 0 0 0 0 0 1 2 0 0.1 0.2";
  const auto v = b.dir.write("short.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(v, opt); },
                     {v.string() + ":11:", "expected 12 values", "got 11"});
  a = ls;
  a.push_back(ls.back());
  const auto w = b.dir.write("more.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(w, opt); },
                     {w.string() + ":14:", "more entry lines", "(4)"});
  a = ls;
  a.erase(a.begin() + 12);
  const auto x = b.dir.write("fewer.local", BadLocal::join(a) + BadLocal::join(ls));
  expect_input_error([&] { read_dump_local(x, opt); },
                     {x.string() + ":13:", "NUMBER OF ENTRIES is 4 but only 3"});
  a = ls;
  a[2] = "ITEM: NUMBER OF ATOMS";
  const auto y = b.dir.write("atoms.local", BadLocal::join(a));
  expect_input_error([&] { read_dump_local(y, opt); }, {y.string() + ":3:", "dump custom"});
}

}  // namespace
}  // namespace fingering::particles

// The real LIGGGHTS 3.8 run in data_samples/liggghts (in.layered_bed): what the readers give must
// agree with the input deck, with the text of the files (counted independently), and with
// mechanics (a settled bed is in equilibrium: per-particle force balance, walls carry the weight).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include "fingering/particles/checks.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/dump_local.hpp"
#include "fingering/testing/input_error.hpp"
#include "test_util.hpp"

namespace fingering::particles {
namespace {

using testing::samples;

// From in.layered_bed.
constexpr double kDt = 1e-5;
constexpr double kG = 9.81;
constexpr std::int64_t kSettledStep = 80000;
constexpr std::size_t kLight = 660, kHeavy = 2 * 1040;
const double kRadiiLight[] = {0.000765, 0.00085, 0.000935};
const double kRadiiHeavy[] = {0.000522, 0.00058, 0.000638};

DumpCustomOptions options() {
  DumpCustomOptions o;
  o.timestep_s = kDt;
  return o;
}

DumpLocalOptions pair_layout() {
  DumpLocalOptions o;
  o.layout = ContactLayout::from_keywords("pos id force");
  return o;
}

DumpLocalOptions wall_layout() {
  DumpLocalOptions o;
  o.layout = ContactLayout::from_keywords("", ContactKind::kWall);  // the compute had no keywords
  return o;
}

// Independent count: the values after "ITEM: NUMBER OF ATOMS|ENTRIES" and the data lines that
// follow each "ITEM: ATOMS|ENTRIES" line, read with plain getline.
struct TextCounts {
  std::vector<long> header;
  std::vector<long> lines;
};
TextCounts count_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  TextCounts c;
  std::string line;
  bool data = false;
  while (std::getline(f, line)) {
    if (line.starts_with("ITEM: NUMBER OF")) {
      std::getline(f, line);
      c.header.push_back(std::stol(line));
      data = false;
    } else if (line.starts_with("ITEM: ATOMS") || line.starts_with("ITEM: ENTRIES")) {
      c.lines.push_back(0);
      data = true;
    } else if (line.starts_with("ITEM:")) {
      data = false;
    } else if (data) {
      ++c.lines.back();
    }
  }
  return c;
}

bool near_one_of(double r, const double (&set)[3]) {
  for (double v : set) {
    if (std::abs(r - v) < 1e-12) return true;
  }
  return false;
}

class Settled : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    snapshot_ = new Snapshot(read_dump_custom(samples() / "dump.settled.txt", options()).at(0));
    pairs_ = new Contacts(read_dump_local(samples() / "pair.settled.local", pair_layout()).at(0));
    walls_ = new Contacts(read_dump_local(samples() / "wall.settled.local", wall_layout()).at(0));
  }
  static void TearDownTestSuite() {
    delete snapshot_;
    delete pairs_;
    delete walls_;
  }
  static const Snapshot& s() { return *snapshot_; }
  static const Contacts& pairs() { return *pairs_; }
  static const Contacts& walls() { return *walls_; }

 private:
  static Snapshot* snapshot_;
  static Contacts* pairs_;
  static Contacts* walls_;
};
Snapshot* Settled::snapshot_ = nullptr;
Contacts* Settled::pairs_ = nullptr;
Contacts* Settled::walls_ = nullptr;

TEST_F(Settled, CountsMatchTheHeaderAndTheDeck) {
  const auto text = count_text(samples() / "dump.settled.txt");
  ASSERT_EQ(text.header.size(), 1u);
  EXPECT_EQ(text.lines[0], text.header[0]);
  EXPECT_EQ(s().size(), static_cast<std::size_t>(text.header[0]));
  EXPECT_EQ(s().size(), kLight + kHeavy);
  EXPECT_EQ(std::count(s().type.begin(), s().type.end(), 1), static_cast<long>(kLight));
  EXPECT_EQ(std::count(s().type.begin(), s().type.end(), 2), static_cast<long>(kHeavy));
  EXPECT_EQ(s().step, kSettledStep);
  EXPECT_TRUE(s().time_known);
  EXPECT_NEAR(s().time_s, 0.8, 1e-12);
  const auto ptext = count_text(samples() / "pair.settled.local");
  EXPECT_EQ(pairs().size(), static_cast<std::size_t>(ptext.header.at(0)));
  EXPECT_EQ(ptext.lines.at(0), ptext.header.at(0));
  const auto wtext = count_text(samples() / "wall.settled.local");
  EXPECT_EQ(walls().size(), static_cast<std::size_t>(wtext.header.at(0)));
  EXPECT_EQ(pairs().step, kSettledStep);
  EXPECT_EQ(walls().step, kSettledStep);
}

TEST_F(Settled, BoxIsTheDecksBox) {
  // region domain block -0.001 0.041 0.0 0.006 -0.001 0.045; boundary f p f
  EXPECT_EQ(s().box.lo, Eigen::Vector3d(-0.001, 0.0, -0.001));
  EXPECT_EQ(s().box.hi, Eigen::Vector3d(0.041, 0.006, 0.045));
  EXPECT_EQ(s().box.periodic, (std::array<bool, 3>{false, true, false}));
  EXPECT_EQ(pairs().box.hi, s().box.hi);
}

TEST_F(Settled, IdsUniqueRadiiAndMassesFromTheTemplates) {
  std::set<std::int64_t> ids(s().id.begin(), s().id.end());
  EXPECT_EQ(ids.size(), s().size());
  EXPECT_EQ(*ids.begin(), 1);
  EXPECT_EQ(*ids.rbegin(), static_cast<std::int64_t>(s().size()));
  std::map<double, int> per_radius;
  for (std::size_t i = 0; i < s().size(); ++i) {
    const bool light = s().type[i] == 1;
    const double r = s().radius_m[i];
    EXPECT_TRUE(near_one_of(r, light ? kRadiiLight : kRadiiHeavy))
        << "id " << s().id[i] << " r " << r;
    const double rho = light ? 2500.0 : 6000.0;
    const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(s().mass_kg[i], m, 1e-5 * m) << "id " << s().id[i];  // "%g" keeps 6 digits
    ++per_radius[r];
  }
  // particledistribution/discrete/numberbased 0.25 0.5 0.25 of each species.
  const std::map<double, int> expected = {{0.000522, 520},
                                          {0.00058, 1040},
                                          {0.000638, 520},
                                          {0.000765, 165},
                                          {0.00085, 330},
                                          {0.000935, 165}};
  EXPECT_EQ(per_radius, expected);
}

TEST_F(Settled, ParticlesAreInsideTheContainerAndAtRest) {
  double vmax = 0.0;
  for (std::size_t i = 0; i < s().size(); ++i) {
    const auto& x = s().position_m[i];
    const double r = s().radius_m[i];
    // Walls at x = 0, x = 0.04 m and z = 0; overlaps are a few micrometres.
    EXPECT_GT(x[0], r - 5e-5);
    EXPECT_LT(x[0], 0.04 - r + 5e-5);
    EXPECT_GT(x[2], r - 5e-5);
    EXPECT_GE(x[1], 0.0);
    EXPECT_LT(x[1], 0.006);
    vmax = std::max(vmax, s().velocity_m_per_s[i].norm());
  }
  EXPECT_LT(vmax, 1e-3) << "settled bed";
  // Heavy over light: the mean height of the heavy particles is above that of the light ones.
  double zl = 0, zh = 0;
  for (std::size_t i = 0; i < s().size(); ++i) (s().type[i] == 1 ? zl : zh) += s().position_m[i][2];
  EXPECT_GT(zh / kHeavy, zl / kLight + 0.005);
}

TEST_F(Settled, ContactsReferToExistingParticlesAndCarryTheirPositions) {
  check_contacts(pairs(), s());
  check_contacts(walls(), s());
  const auto m = match_contacts(pairs(), s());
  std::size_t periodic = 0;
  for (std::size_t k = 0; k < pairs().size(); ++k) {
    // The same "%g" text in both files: identical numbers.
    EXPECT_EQ(pairs().position_i_m[k], s().position_m[m.i[k]]) << k;
    EXPECT_EQ(pairs().position_j_m[k], s().position_m[static_cast<std::size_t>(m.j[k])]) << k;
    // Contacts touch: centre distance (minimum image in y) below the sum of radii, up to the
    // rounding of positions to six digits (< 1e-7 m).
    Eigen::Vector3d d = pairs().position_i_m[k] - pairs().position_j_m[k];
    if (pairs().periodic[k] != 0) {
      ++periodic;
      d[1] -= 0.006 * std::round(d[1] / 0.006);
    }
    const double sum = s().radius_m[m.i[k]] + s().radius_m[static_cast<std::size_t>(m.j[k])];
    EXPECT_LT(d.norm(), sum + 2e-7) << k;
    EXPECT_GT(d.norm(), sum - 1e-4) << k;
    // Force on i by j is repulsive: it points from j to i.
    EXPECT_GT(pairs().force_on_i_n[k].dot(d), 0.0) << k;
  }
  EXPECT_GT(periodic, 100u) << "the bed is periodic in y";
  // Wall rows: mesh 0 is the floor, contact point below the particle on z = 0.
  const auto w = match_contacts(walls(), s());
  std::set<int> meshes;
  for (std::size_t k = 0; k < walls().size(); ++k) {
    meshes.insert(walls().wall_mesh_id[k]);
    EXPECT_EQ(walls().position_i_m[k], s().position_m[w.i[k]]);
    EXPECT_EQ(w.j[k], -1);
    if (walls().wall_mesh_id[k] == 0) {
      EXPECT_EQ(walls().contact_point_m[k][2], 0.0);
      EXPECT_EQ(walls().contact_point_m[k][0], walls().position_i_m[k][0]);
      EXPECT_GT(walls().force_on_i_n[k][2], 0.0) << "the floor pushes up";
    }
  }
  EXPECT_EQ(meshes, (std::set<int>{0, 1, 2}));
}

TEST_F(Settled, WallsCarryTheWeightOfTheBed) {
  double weight = 0.0;
  for (double m : s().mass_kg) weight += m * kG;
  double wall_fz = 0.0, floor_fz = 0.0;
  for (std::size_t k = 0; k < walls().size(); ++k) {
    wall_fz += walls().force_on_i_n[k][2];
    if (walls().wall_mesh_id[k] == 0) floor_fz += walls().force_on_i_n[k][2];
  }
  EXPECT_NEAR(weight, 0.14382, 1e-4);  // sum of m g of 660 + 2080 particles
  EXPECT_NEAR(wall_fz / weight, 1.0, 0.005);
  // The side walls carry a little by friction (a Janssen effect), the floor the rest.
  EXPECT_GT(floor_fz / weight, 0.95);
  EXPECT_LT(floor_fz / weight, 1.0);
}

TEST_F(Settled, EveryParticleIsInEquilibrium) {
  // Sum of contact forces on each particle (pair rows act on i and, reversed, on j) plus
  // gravity equals the total force LIGGGHTS dumped (fx fy fz), which is ~0 at rest.
  const auto m = match_contacts(pairs(), s());
  const auto w = match_contacts(walls(), s());
  std::vector<Eigen::Vector3d> sum(s().size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < pairs().size(); ++k) {
    sum[m.i[k]] += pairs().force_on_i_n[k];
    sum[static_cast<std::size_t>(m.j[k])] -= pairs().force_on_i_n[k];
  }
  for (std::size_t k = 0; k < walls().size(); ++k) sum[w.i[k]] += walls().force_on_i_n[k];
  double worst = 0.0, mean_weight = 0.0;
  for (std::size_t i = 0; i < s().size(); ++i) {
    sum[i][2] -= s().mass_kg[i] * kG;
    worst = std::max(worst, (sum[i] - s().force_n[i]).norm());
    mean_weight += s().mass_kg[i] * kG / static_cast<double>(s().size());
  }
  // A wrong sign or a mismatched id would leave residuals of the order of the weight (5e-5 N).
  EXPECT_LT(worst, 1e-3 * mean_weight) << "worst residual " << worst << " N";
}

TEST_F(Settled, ContactsAcrossAPlaneCarryTheWeightAbove) {
  // Static equilibrium of the particles above z = h: the contacts from below (and the side
  // walls) hold their weight. h = 12 mm is near the heavy/light interface.
  const double h = 0.012;
  const auto m = match_contacts(pairs(), s());
  const auto w = match_contacts(walls(), s());
  auto above = [&](std::size_t i) { return s().position_m[i][2] > h; };
  double weight = 0.0, carried = 0.0;
  for (std::size_t i = 0; i < s().size(); ++i) {
    // Contacts on i = m g + (dumped total force, ~0 at rest).
    if (above(i)) weight += s().mass_kg[i] * kG + s().force_n[i][2];
  }
  for (std::size_t k = 0; k < pairs().size(); ++k) {
    const bool ai = above(m.i[k]), aj = above(static_cast<std::size_t>(m.j[k]));
    if (ai && !aj) carried += pairs().force_on_i_n[k][2];
    if (aj && !ai) carried -= pairs().force_on_i_n[k][2];
  }
  for (std::size_t k = 0; k < walls().size(); ++k) {
    if (above(w.i[k])) carried += walls().force_on_i_n[k][2];
  }
  EXPECT_GT(weight, 0.05);
  EXPECT_NEAR(carried / weight, 1.0, 1e-5);  // measured: 1 - 8e-8
}

TEST(Vibrated, SnapshotsContactsAndMotion) {
  const auto snaps = read_dump_custom(samples() / "dump.vibrated.txt", options());
  const auto text = count_text(samples() / "dump.vibrated.txt");
  ASSERT_EQ(snaps.size(), 5u);
  ASSERT_EQ(text.header.size(), 5u);
  const Snapshot settled = read_dump_custom(samples() / "dump.settled.txt", options()).at(0);
  const std::set<std::int64_t> ids0(settled.id.begin(), settled.id.end());
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    EXPECT_EQ(snaps[k].step, 84000 + 4000 * static_cast<std::int64_t>(k));
    EXPECT_NEAR(snaps[k].time_s, 0.84 + 0.04 * static_cast<double>(k), 1e-12);
    EXPECT_EQ(snaps[k].size(), static_cast<std::size_t>(text.header[k]));
    EXPECT_EQ(text.lines[k], text.header[k]);
    EXPECT_EQ(std::set<std::int64_t>(snaps[k].id.begin(), snaps[k].id.end()), ids0);
  }
  // The shaking moved the particles: rms horizontal displacement over 0.16 s above 0.1 mm.
  const auto& last = snaps.back();
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < last.size(); ++i) index[last.id[i]] = i;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < settled.size(); ++i) {
    const double dx = last.position_m[index[settled.id[i]]][0] - settled.position_m[i][0];
    sum2 += dx * dx;
  }
  EXPECT_GT(std::sqrt(sum2 / static_cast<double>(settled.size())), 1e-4);

  const auto pairs = read_dump_local(samples() / "pair.vibrated.local", pair_layout());
  const auto walls = read_dump_local(samples() / "wall.vibrated.local", wall_layout());
  ASSERT_EQ(pairs.size(), 2u);
  ASSERT_EQ(walls.size(), 2u);
  for (std::size_t b = 0; b < 2; ++b) {
    const std::int64_t step = 88000 + 8000 * static_cast<std::int64_t>(b);
    EXPECT_EQ(pairs[b].step, step);
    EXPECT_EQ(walls[b].step, step);
    const Snapshot& snap = snaps[1 + 2 * b];
    ASSERT_EQ(snap.step, step);
    check_contacts(pairs[b], snap);
    check_contacts(walls[b], snap);
    // The floor moves as z = A sin(2 pi f t), A = 0.5 mm: contact points on it lie within +-A.
    for (std::size_t k = 0; k < walls[b].size(); ++k) {
      if (walls[b].wall_mesh_id[k] == 0) {
        EXPECT_LE(std::abs(walls[b].contact_point_m[k][2]), 0.0005 + 1e-9);
      }
    }
  }
  // Contacts of one step belong to that step's snapshot only.
  EXPECT_INPUT_ERROR(
      check_contacts(pairs[0], snaps[0]),
      (samples() / "pair.vibrated.local").string() +
          ":1: contacts of step 88000 do not belong to the snapshot of step 84000 (" +
          (samples() / "dump.vibrated.txt").string() + ":1)");
}

}  // namespace
}  // namespace fingering::particles

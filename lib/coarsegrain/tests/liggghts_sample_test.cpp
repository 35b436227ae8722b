// The real LIGGGHTS sample (data_samples/liggghts: a settled, layered binary bed in a container
// with side walls at x = 0 and 40 mm, a floor at z = 0, periodic in y over 6 mm) read with the
// particles readers and coarse-grained: the vertical stress must carry the weight above, less
// what friction on the side walls holds up (Janssen), and the CG must satisfy its own momentum
// balance exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "fingering/coarsegrain/analysis.hpp"
#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/coarsegrain/kernel.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/dump_local.hpp"

namespace fingering::coarsegrain {
namespace {

const std::filesystem::path kDir = std::filesystem::path(FINGERING_SAMPLES_DIR) / "liggghts";
constexpr double kG = 9.81;
constexpr double kWidth = 40e-3, kDepth = 6e-3;  // container x extent and periodic y extent

struct Sample {
  particles::Snapshot snap;
  std::vector<particles::Contacts> contacts;  // pairs, walls
};

Sample load_settled() {
  Sample s;
  s.snap = particles::read_dump_custom(kDir / "dump.settled.txt").at(0);
  particles::DumpLocalOptions pair;
  pair.layout = particles::ContactLayout::from_keywords("pos id force");
  s.contacts.push_back(particles::read_dump_local(kDir / "pair.settled.local", pair).at(0));
  particles::DumpLocalOptions wall;
  wall.layout = particles::ContactLayout::from_keywords("", particles::ContactKind::kWall);
  s.contacts.push_back(particles::read_dump_local(kDir / "wall.settled.local", wall).at(0));
  return s;
}

/// Phi(u) = int_{-inf}^{u} psi_1, by composite Simpson quadrature of the kernel's 1D marginal
/// (independent of the grid code), split at 0 where the marginals have a kink.
double cumulative(const Kernel& k, double u) {
  const double R = k.support_m();
  if (u <= -R) return 0.0;
  if (u >= R) return 1.0;
  auto simpson = [&](double a, double b) {
    const int n = 100;  // even
    const double h = (b - a) / n;
    double sum = k.reduced(1, a) + k.reduced(1, b);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * k.reduced(1, a + i * h);
    return sum * h / 3.0;
  };
  return u <= 0.0 ? simpson(-R, u) : simpson(-R, 0.0) + simpson(0.0, u);
}

Options profile_options(KernelType kernel, double width_m) {
  Options o;
  o.kernel = kernel;
  o.width_m = width_m;
  particles::Box region;
  region.lo = Eigen::Vector3d(0.0, 0.0, 0.0);  // the container: the averaging window in x, y
  region.hi = Eigen::Vector3d(kWidth, kDepth, 40e-3);
  o.grid.region = region;
  o.grid.axes = {false, false, true};
  o.grid.spacing_m = {0.0, 0.0, 0.25e-3};
  return o;
}

TEST(LiggghtsSample, ReadsAndMatchesTheContainer) {
  const Sample s = load_settled();
  ASSERT_EQ(s.snap.size(), 2740u);
  EXPECT_TRUE(s.snap.box.periodic[1]);
  EXPECT_FALSE(s.snap.box.periodic[0]);
  ASSERT_GT(s.contacts[0].size(), 1000u);
  ASSERT_GT(s.contacts[1].size(), 50u);
  EXPECT_TRUE(s.contacts[1].has_contact_points());
}

class LiggghtsSampleByKernel : public ::testing::TestWithParam<KernelType> {};

TEST_P(LiggghtsSampleByKernel, VerticalStressCarriesTheWeightLessTheSideWalls) {
  const Sample s = load_settled();
  const double w = GetParam() == KernelType::kGaussian ? 1.0e-3 : 2.0e-3;
  const Options o = profile_options(GetParam(), w);
  const Fields f = coarse_grain(s.snap, s.contacts, o);
  ASSERT_TRUE(f.with_contacts);
  const Kernel k(o.kernel, o.width_m);
  const double area = kWidth * kDepth;

  // Vertical force of the side walls (meshes 1 and 2; mesh 0 is the floor) and of the floor.
  const particles::Contacts& walls = s.contacts[1];
  double side_z = 0.0, floor_z = 0.0, weight = 0.0, zmax = 0.0;
  for (std::size_t c = 0; c < walls.size(); ++c)
    (walls.wall_mesh_id[c] == 0 ? floor_z : side_z) += walls.force_on_i_n[c][2];
  for (std::size_t i = 0; i < s.snap.size(); ++i) {
    weight += s.snap.mass_kg[i] * kG;
    zmax = std::max(zmax, s.snap.position_m[i][2] + s.snap.radius_m[i]);
  }
  // The bed is settled: floor plus side walls hold its weight.
  EXPECT_NEAR((floor_z + side_z) / weight, 1.0, 0.01);
  std::printf(
      "[ sample ] weight %.4g N, floor %.4g N, side walls %.4g N (%.1f %%), bed top %.2f mm\n",
      weight,
      floor_z,
      side_z,
      100.0 * side_z / weight,
      zmax * 1e3);

  // Contact force on each particle from the rows themselves (pairs: +f on i, -f on j).
  std::vector<double> fcz(s.snap.size(), 0.0);
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < s.snap.size(); ++i) index[s.snap.id[i]] = i;
  for (const particles::Contacts& c : s.contacts)
    for (std::size_t r = 0; r < c.size(); ++r) {
      fcz[index.at(c.id_i[r])] += c.force_on_i_n[r][2];
      if (c.id_j[r] != particles::Contacts::kWallId)
        fcz[index.at(c.id_j[r])] -= c.force_on_i_n[r][2];
    }

  double worst_exact = 0.0, worst_balance = 0.0, worst_hydro_low = 0.0;
  int checked = 0;
  for (int iz = 0; iz < f.grid.n[2]; ++iz) {
    const double z = f.grid.coordinate_m[2][iz];
    if (z < 3e-3 || z > zmax - 5e-3) continue;  // away from floor and free surface
    double exact = 0.0, balance = 0.0, hydro = 0.0;
    for (std::size_t i = 0; i < s.snap.size(); ++i) {
      const double phi = cumulative(k, s.snap.position_m[i][2] - z);
      if (phi == 0.0) continue;
      exact += fcz[i] * phi;
      hydro += s.snap.mass_kg[i] * kG * phi;
    }
    balance = hydro;
    for (std::size_t c = 0; c < walls.size(); ++c) {
      const double phi = cumulative(k, walls.contact_point_m[c][2] - z);
      exact -= walls.force_on_i_n[c][2] * phi;
      if (walls.wall_mesh_id[c] != 0) balance -= walls.force_on_i_n[c][2] * phi;
    }
    exact /= area;
    balance /= area;
    hydro /= area;
    const double szz = f.contact_stress_pa(iz, component(2, 2));
    // 1) The CG's own momentum balance, d sigma_zz / dz = -(contact force density) + wall
    //    sources, integrated from the free surface: exact up to the quadrature of Phi.
    EXPECT_NEAR(szz, exact, 1e-8 * hydro) << "z = " << z;
    // 2) Physics: a static bed (contact forces = weights) carries the weight above less what the
    //    side walls hold up.
    EXPECT_NEAR(szz, balance, 0.01 * hydro) << "z = " << z;
    // 3) And the weight above alone: the side walls carry only ~1 % here (see below).
    EXPECT_NEAR(szz, hydro, 0.03 * hydro) << "z = " << z;
    worst_exact = std::max(worst_exact, std::abs(szz - exact) / hydro);
    worst_balance = std::max(worst_balance, std::abs(szz - balance) / hydro);
    worst_hydro_low = std::max(worst_hydro_low, (hydro - szz) / hydro);
    ++checked;
  }
  EXPECT_GT(checked, 40);
  std::printf(
      "[ sample ] %s w = %.1f mm: max |szz - exact| %.2e, |szz - (weight - side walls)| %.2e, "
      "szz below the weight above by up to %.1f %% of it\n",
      std::string(to_string(GetParam())).c_str(),
      w * 1e3,
      worst_exact,
      worst_balance,
      100.0 * worst_hydro_low);
  // The kinetic part of a settled bed is negligible.
  EXPECT_LT(f.kinetic_stress_pa.abs().maxCoeff(), 1e-6 * f.contact_stress_pa.abs().maxCoeff());
}

INSTANTIATE_TEST_SUITE_P(
    Kernels,
    LiggghtsSampleByKernel,
    ::testing::Values(KernelType::kHeaviside, KernelType::kGaussian, KernelType::kLucy),
    [](const ::testing::TestParamInfo<KernelType>& p) { return std::string(to_string(p.param)); });

TEST(LiggghtsSample, BulkSolidFractionAndLayers) {
  const Sample s = load_settled();
  Options o = profile_options(KernelType::kHeaviside, 2e-3);
  const Fields f = coarse_grain(s.snap, nullptr, o);
  BulkOptions b;
  b.wall_margin_m = {5e-3, 0.0, 3e-3};  // a 1D profile: only the floor margin applies
  b.surface_margin_m = 3e-3;
  const BulkSolidFraction bulk = solid_fraction_bulk(f, b);
  std::printf(
      "[ sample ] bulk solid fraction %.4f +- %.4f over z %.1f..%.1f mm, free surface %.2f mm\n",
      bulk.mean,
      bulk.stddev,
      bulk.z_lo_m * 1e3,
      bulk.z_hi_m * 1e3,
      bulk.free_surface_m * 1e3);
  // A poured, settled polydisperse bed: random loose to random close packing.
  EXPECT_GT(bulk.mean, 0.55);
  EXPECT_LT(bulk.mean, 0.64);
  // Heavy (type 2) on top of light (type 1).
  const HeightProfile light = profile_z(f.grid, f.solid_fraction_by_type.at(1));
  const HeightProfile heavy = profile_z(f.grid, f.solid_fraction_by_type.at(2));
  const auto at = [&](const HeightProfile& p, double z) {
    return p.value[static_cast<Eigen::Index>(z / 0.25e-3)];
  };
  EXPECT_GT(at(light, 5e-3), 0.5);
  EXPECT_LT(at(heavy, 5e-3), 0.02);
  EXPECT_GT(at(heavy, 18e-3), 0.5);
  EXPECT_LT(at(light, 18e-3), 0.02);
}

TEST(LiggghtsSample, TimeAverageOfTheVibratedBed) {
  const std::vector<particles::Snapshot> snaps =
      particles::read_dump_custom(kDir / "dump.vibrated.txt");
  ASSERT_GE(snaps.size(), 2u);
  Options o = profile_options(KernelType::kLucy, 2e-3);
  o.grid.region->lo[2] = -1e-3;  // the floor moves by +-0.5 mm
  const Fields avg = coarse_grain_average(snaps, {}, o);
  EXPECT_EQ(avg.snapshots, snaps.size());
  TimeAverage manual;
  for (const auto& s : snaps) manual.add(coarse_grain(s, nullptr, o));
  const Fields m = manual.result();
  EXPECT_TRUE(
      ((avg.density_kg_per_m3 - m.density_kg_per_m3).abs() <= 1e-9 * m.density_kg_per_m3.maxCoeff())
          .all());
  // The shaken bed has velocity fluctuations: a positive kinetic pressure inside it.
  const Eigen::Index mid = static_cast<Eigen::Index>(avg.grid.n[2] / 4);
  EXPECT_GT(avg.kinetic_stress_pa(mid, component(2, 2)), 0.0);
  EXPECT_GT(avg.density_kg_per_m3[mid], 1000.0);
}

}  // namespace
}  // namespace fingering::coarsegrain

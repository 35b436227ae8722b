// Contact stress: the branch-vector line integral (Eq. B5), wall contacts, and a bed at rest whose
// stress must balance the weight above.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fingering/coarsegrain/analysis.hpp"
#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/error.hpp"
#include "test_util.hpp"

namespace fingering::coarsegrain {
namespace {

using test::add_particle;

const KernelType kAll[] = {KernelType::kHeaviside, KernelType::kGaussian, KernelType::kLucy};
std::string kname(const ::testing::TestParamInfo<KernelType>& info) {
  return std::string(to_string(info.param));
}
class StressByKernel : public ::testing::TestWithParam<KernelType> {};

/// Sum over the grid of the contact stress times the cell volume: int sigma_c dV.
Eigen::Matrix3d integrated(const Fields& f) {
  Eigen::Matrix3d m;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      m(a, b) = f.contact_stress_pa.col(component(a, b)).sum() * f.grid.cell_volume_m3();
  return m;
}

TEST_P(StressByKernel, OneContactStraddlingCellsIntegratesToMinusForceTimesBranch) {
  particles::Snapshot s;
  s.source = "pair";
  s.box.hi = Eigen::Vector3d(12e-3, 12e-3, 12e-3);
  const Eigen::Vector3d ri(5.1e-3, 6.3e-3, 5.7e-3),
      rj = ri + Eigen::Vector3d(0.9e-3, -0.5e-3, 1.1e-3);
  add_particle(s, 1, ri, 0.8e-3, 1e-6);
  add_particle(s, 1, rj, 0.8e-3, 1e-6);
  particles::Contacts c;
  c.source = "pair contacts";
  c.id_i = {1};
  c.id_j = {2};
  // Repulsive normal part plus a tangential part: the tensor is not symmetric.
  const Eigen::Vector3d b = rj - ri;
  const Eigen::Vector3d f = -2.0 * b.normalized() + Eigen::Vector3d(0.3, 0.4, 0.1);
  c.force_on_i_n = {f};
  const Eigen::Matrix3d expected = -f * b.transpose();
  EXPECT_GT(expected.trace(), 0.0);  // compression positive
  for (const char* axes : {"o", "z", "xz", "xyz"}) {
    Options o;
    o.kernel = GetParam();
    o.width_m = 1.0e-3;
    o.grid.axes = parse_axes(axes, "test");
    o.grid.spacing_m = {0.1e-3, 0.1e-3, 0.1e-3};  // the branch crosses ~10 cells per axis
    particles::Box region;                        // room for the kernels around the pair
    region.lo = Eigen::Vector3d(1.5e-3, 2e-3, 2e-3);
    region.hi = Eigen::Vector3d(9.5e-3, 10e-3, 10.5e-3);
    o.grid.region = region;
    const Fields fl = coarse_grain(s, &c, o);
    ASSERT_TRUE(fl.with_contacts);
    // Point sampling converges like the spacing where the kernel jumps (Heaviside everywhere, the
    // cut Gaussian in 3D), much faster otherwise.
    const bool jump = GetParam() == KernelType::kGaussian && std::string(axes) == "xyz";
    const double tol = GetParam() == KernelType::kHeaviside ? 4e-3 : jump ? 1e-4 : 1e-6;
    EXPECT_LT((integrated(fl) - expected).norm(), tol * expected.norm()) << axes << "\n"
                                                                         << integrated(fl);
    // The total stress includes it, and P = tr / 3.
    const Eigen::Index peak = [&] {
      Eigen::Index i;
      fl.contact_stress_pa.col(0).maxCoeff(&i);
      return i;
    }();
    EXPECT_DOUBLE_EQ(fl.pressure_pa[peak],
                     (fl.stress_pa(peak, 0) + fl.stress_pa(peak, 4) + fl.stress_pa(peak, 8)) / 3.0);
  }
}

TEST_P(StressByKernel, ContactStressLiesAlongTheBranch) {
  // A vertical pair far from both ends of a long profile: the stress sits between the centres
  // (smeared by the kernel), and a narrow kernel reproduces the line stress f b / (A |b|) there.
  particles::Snapshot s;
  s.box.hi = Eigen::Vector3d(4e-3, 4e-3, 40e-3);
  add_particle(s, 1, Eigen::Vector3d(2e-3, 2e-3, 10e-3), 7e-3, 1e-6);
  add_particle(s, 1, Eigen::Vector3d(2e-3, 2e-3, 30e-3), 7e-3, 1e-6);  // a 20 mm "contact"
  particles::Contacts c;
  c.id_i = {1};
  c.id_j = {2};
  c.force_on_i_n = {Eigen::Vector3d(0, 0, -3.0)};
  Options o;
  o.kernel = GetParam();
  o.width_m = 1e-3;
  o.grid.cells = {1, 1, 400};
  const Fields f = coarse_grain(s, &c, o);
  const double line = 3.0 / (4e-3 * 4e-3);  // |f| / A inside the segment
  for (int iz = 0; iz < 400; ++iz) {
    const double z = f.grid.coordinate_m[2][iz];
    const double szz = f.contact_stress_pa(iz, component(2, 2));
    if (z > 13.5e-3 && z < 26.5e-3) {
      EXPECT_NEAR(szz, line, 1e-9 * line) << z;
    }
    if (z < 6.5e-3 || z > 33.5e-3) {
      EXPECT_EQ(szz, 0.0) << z;
    }
  }
}

TEST_P(StressByKernel, WallContactBranchRunsToTheContactPoint) {
  particles::Snapshot s;
  s.source = "wall";
  s.box.hi = Eigen::Vector3d(10e-3, 10e-3, 10e-3);
  add_particle(s, 1, Eigen::Vector3d(5e-3, 5e-3, 4e-3), 0.6e-3, 1e-6);
  particles::Contacts c;
  c.id_i = {1};
  c.id_j = {particles::Contacts::kWallId};
  c.force_on_i_n = {Eigen::Vector3d(0.0, 0.2, 1.5)};
  c.contact_point_m = {Eigen::Vector3d(5e-3, 5e-3, 3.4e-3)};
  const Eigen::Matrix3d expected =
      -c.force_on_i_n[0] * (c.contact_point_m[0] - s.position_m[0]).transpose();
  Options o;
  o.kernel = GetParam();
  o.width_m = 1e-3;
  o.grid.axes = {true, true, true};
  o.grid.spacing_m = {0.1e-3, 0.1e-3, 0.1e-3};
  particles::Box region;
  region.lo = Eigen::Vector3d(1.5e-3, 1.5e-3, 0.0);
  region.hi = Eigen::Vector3d(8.5e-3, 8.5e-3, 7.5e-3);
  o.grid.region = region;
  const Fields f = coarse_grain(s, &c, o);
  const double tol = GetParam() == KernelType::kHeaviside  ? 5e-3
                     : GetParam() == KernelType::kGaussian ? 1e-4
                                                           : 1e-6;
  EXPECT_LT((integrated(f) - expected).norm(), tol * expected.norm()) << integrated(f);
  EXPECT_GT(expected(2, 2), 0.0);  // a floor pushing up on a particle is compression
}

INSTANTIATE_TEST_SUITE_P(Kernels, StressByKernel, ::testing::ValuesIn(kAll), kname);

/// A simple cubic stack at rest on the floor z = 0: each vertical chain carries the weight of the
/// spheres above it, no lateral forces.
struct RestingBed {
  particles::Snapshot snap;
  particles::Contacts contacts;
  double rho_bulk = 0.0;  ///< m / d^3
  double height = 0.0;    ///< nz d
};

RestingBed resting_bed(int nx, int ny, int nz, double d, double rho_p, double g) {
  RestingBed bed;
  bed.snap = test::simple_cubic(nx, ny, nz, d, rho_p);
  bed.snap.source = "resting bed";
  bed.snap.box.hi[2] = (nz + 10) * d;  // room above the free surface
  const double m = bed.snap.mass_kg[0];
  bed.rho_bulk = m / (d * d * d);
  bed.height = nz * d;
  auto& c = bed.contacts;
  c.source = "resting bed contacts";
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      // Floor: pushes the bottom sphere up with the weight of its whole column.
      c.id_i.push_back(test::sc_id(nx, ny, ix, iy, 0));
      c.id_j.push_back(particles::Contacts::kWallId);
      c.force_on_i_n.push_back(Eigen::Vector3d(0, 0, m * g * nz));
      c.contact_point_m.push_back(Eigen::Vector3d((ix + 0.5) * d, (iy + 0.5) * d, 0.0));
      for (int iz = 0; iz + 1 < nz; ++iz) {
        // The sphere above pushes the one below down with the weight of the nz - 1 - iz above.
        c.id_i.push_back(test::sc_id(nx, ny, ix, iy, iz));
        c.id_j.push_back(test::sc_id(nx, ny, ix, iy, iz + 1));
        c.force_on_i_n.push_back(Eigen::Vector3d(0, 0, -m * g * (nz - 1 - iz)));
        c.contact_point_m.push_back(Eigen::Vector3d::Zero());  // unused for particle pairs
      }
    }
  return bed;
}

TEST_P(StressByKernel, BedAtRestCarriesTheWeightAbove) {
  const double d = 1.5e-3, g = 9.81;
  const int nx = 24, nz = 40;
  const RestingBed bed = resting_bed(nx, 4, nz, d, 2500.0, g);
  Options o;
  o.kernel = GetParam();
  o.width_m = 1.5 * d;
  const double support = GetParam() == KernelType::kGaussian ? 3.0 * o.width_m : o.width_m;
  // Away from the floor and the free surface by more than the kernel's reach.
  auto deep_enough = [&](double z) { return z > support + d && z < bed.height - support - 2 * d; };
  auto check = [&](double szz, double sxx, double p, double z, const std::string& what) {
    const double hydro = bed.rho_bulk * g * (bed.height - z);
    EXPECT_NEAR(szz, hydro, 0.03 * hydro) << what << " z = " << z;
    EXPECT_EQ(sxx, 0.0) << what;
    EXPECT_NEAR(p, szz / 3.0, 1e-12 * hydro) << what;
  };

  // 1D profile: the average over the x-y cross-section.
  o.grid.axes = {false, false, true};
  o.grid.spacing_m = {0.0, 0.0, 0.25 * d};
  const Fields f1 = coarse_grain(bed.snap, &bed.contacts, o);
  int checked = 0;
  for (Eigen::Index i = 0; i < f1.grid.n[2]; ++i) {
    const double z = f1.grid.coordinate_m[2][i];
    if (!deep_enough(z)) continue;
    check(f1.stress_pa(i, component(2, 2)),
          f1.stress_pa(i, component(0, 0)),
          f1.pressure_pa[i],
          z,
          "z");
    ++checked;
  }
  EXPECT_GT(checked, 100);
  const double zq = 0.5 * bed.height + 0.1e-3;  // between grid points
  const double pq = bed.rho_bulk * g * (bed.height - zq) / 3.0;
  EXPECT_NEAR(pressure_at_height(f1, zq), pq, 0.03 * pq);

  // 2D x-z map: columns farther than the kernel's reach from the side walls. (Nearer, part of
  // the kernel lies beyond the wall, where there is no material: the field drops there.)
  o.grid.axes = {true, false, true};
  o.grid.spacing_m = {0.5 * d, 0.0, 0.25 * d};
  const Fields f2 = coarse_grain(bed.snap, &bed.contacts, o);
  checked = 0;
  for (int iz = 0; iz < f2.grid.n[2]; ++iz) {
    const double z = f2.grid.coordinate_m[2][iz];
    if (!deep_enough(z)) continue;
    for (int ix = 0; ix < f2.grid.n[0]; ++ix) {
      const double x = f2.grid.coordinate_m[0][ix];
      if (x < support || x > nx * d - support) continue;
      const auto i = static_cast<Eigen::Index>(f2.grid.index(ix, 0, iz));
      check(f2.stress_pa(i, component(2, 2)),
            f2.stress_pa(i, component(0, 0)),
            f2.pressure_pa[i],
            z,
            "xz");
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  // Near a side wall the 2D field is lower than the 1D average (the kernel reaches past the wall).
  const auto wall = static_cast<Eigen::Index>(f2.grid.index(0, 0, f2.grid.n[2] / 4));
  EXPECT_LT(f2.stress_pa(wall, component(2, 2)),
            0.9 * f1.stress_pa(f2.grid.n[2] / 4, component(2, 2)));
}

TEST(Stress, BadContactsNameTheirRow) {
  particles::Snapshot s = test::simple_cubic(2, 1, 1, 1e-3, 2500.0);
  s.source = "dump.txt:1";
  s.step = 100;
  particles::Contacts c;
  c.source = "pairs.txt:1";
  c.step = 100;
  c.id_i = {1};
  c.id_j = {7};
  c.force_on_i_n = {Eigen::Vector3d(1, 0, 0)};
  auto message = [&](const particles::Contacts& cc, const Options& o = Options{}) {
    try {
      coarse_grain(s, &cc, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(c),
            "pairs.txt:1 row 0: contact names particle id 7, which is not in the snapshot "
            "dump.txt:1");
  c.id_j = {particles::Contacts::kWallId};
  EXPECT_EQ(message(c),
            "pairs.txt:1: contact 1 is a wall contact but the contacts have no contact points");
  c.id_j = {2};
  c.step = 200;
  EXPECT_EQ(message(c),
            "pairs.txt:1: contacts of step 200 do not belong to the snapshot of step 100 "
            "(dump.txt:1)");
  c.step = 100;
  c.force_on_i_n = {Eigen::Vector3d(std::nan(""), 0, 0)};
  EXPECT_EQ(message(c), "pairs.txt:1: force of entry 0 is NaN or inf");
  c.force_on_i_n = {Eigen::Vector3d(1, 0, 0)};
  // Across a periodic face: the centres are a box length apart unless the minimum image is used.
  s.box.hi[0] = 2e-3;
  s.position_m[1][0] = 1.999e-3;
  s.position_m[0][0] = 0.001e-3;
  EXPECT_EQ(message(c),
            "pairs.txt:1: contact 1 (ids 1, 2) has a branch vector of 1.998 mm, more than 1.5 x "
            "the radii (1.5 mm); "
            "a contact across a periodic face? set Options::periodic");
  Options periodic;
  periodic.periodic = {true, false, false};
  periodic.kernel = KernelType::kGaussian;
  periodic.width_m = 0.3e-3;
  periodic.grid.cells = {1, 1, 100};
  particles::Box region = s.box;  // z room for the whole kernel
  region.lo[2] = -2e-3;
  region.hi[2] = 3e-3;
  periodic.grid.region = region;
  EXPECT_EQ(message(c, periodic), "no error");
  const Fields f = coarse_grain(s, &c, periodic);
  // Minimum image: branch (-0.002 mm, 0, 0), force (1, 0, 0) on i: sigma_xx integrates to +2e-6 N
  // m.
  EXPECT_NEAR(f.contact_stress_pa.col(0).sum() * f.grid.cell_volume_m3(), 2e-6, 1e-3 * 2e-6);
}

}  // namespace
}  // namespace fingering::coarsegrain

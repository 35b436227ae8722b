// Spatial sorting (EngineParams::sort_interval, neighbor.hpp): the particles are reordered by
// cell, the lists and their springs follow the permutation (a spring negated where its pair's
// order swaps), the outputs keep the input order, the physics is that of an engine that never
// sorts (to the rounding of the force sums), and a restored engine continues bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <tuple>

#include "fingering/dem/bytes.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/dem/insertion.hpp"
#include "fingering/testing/input_error.hpp"
#include "test_helpers.hpp"

namespace fingering::dem {
namespace {

using testing::free_space_params;
using testing::sphere_mass;

EngineParams bed_params(std::int64_t sort_interval) {
  EngineParams p = free_space_params(0.3, 0.3, 1e-5);
  p.container.width = 0.008;
  p.container.depth = 0.006;
  p.container.height = 0.05;
  p.container.lid = false;
  p.gravity = 9.81;
  p.threads = 2;
  p.min_parallel_particles = 0;  // the threaded force sum too
  p.sort_interval = sort_interval;
  return p;
}

// ~250 beads poured and stepped `steps` without sorting, returned in their input order and
// shuffled (Fisher-Yates on the toolkit's uniform01, the same on every standard library), so
// that their order is far from the cells'.
ParticleState shuffled_bed(std::int64_t steps) {
  ParticleState s;
  std::mt19937_64 rng(3);
  pour_layer(s, LayerSpec{0, 0.58e-3, 0.1, 6000.0, 0.004, 0.6}, bed_params(0).container, 0, rng);
  Engine e(bed_params(0), s);
  e.prime();
  for (std::int64_t k = 0; k < steps; ++k) e.step();
  ParticleState out = e.state_in_input_order();
  std::vector<std::uint32_t> from(out.size());
  for (std::size_t i = 0; i < from.size(); ++i) from[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = from.size(); i > 1; --i)
    std::swap(from[i - 1], from[static_cast<std::size_t>(uniform01(rng) * static_cast<double>(i))]);
  out.permute(from);
  return out;
}

// Each particle's cell along z, y, x: floor((position - lowest position) / cell), cell = the
// list's cut-off 2 max R + skin (the grid of a box well inside its container starts at the
// lowest particle).
std::vector<std::array<long, 3>> cells(const ParticleState& s, double skin) {
  const double rmax = *std::max_element(s.radius.begin(), s.radius.end());
  const double cell = 2.0 * rmax + skin;
  const double lo[3] = {*std::min_element(s.x.begin(), s.x.end()),
                        *std::min_element(s.y.begin(), s.y.end()),
                        *std::min_element(s.z.begin(), s.z.end())};
  std::vector<std::array<long, 3>> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    out[i] = {static_cast<long>(std::floor((s.z[i] - lo[2]) / cell)),
              static_cast<long>(std::floor((s.y[i] - lo[1]) / cell)),
              static_cast<long>(std::floor((s.x[i] - lo[0]) / cell))};
  return out;
}

TEST(DemSort, PrimeOrdersTheParticlesByCellAndOutputsKeepTheInputOrder) {
  const ParticleState in = shuffled_bed(6000);  // settled enough to be in contact
  Engine plain(bed_params(0), in);
  Engine sorted(bed_params(1000), in);
  plain.prime();
  sorted.prime();
  const ParticleState& s = sorted.state();
  const std::vector<std::uint32_t>& idx = sorted.input_index();
  ASSERT_EQ(idx.size(), in.size());
  // The internal order is by cell (z, then y, then x), particles of one cell in input order.
  const auto key = cells(s, bed_params(0).skin);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    moved += idx[i] != i;
    EXPECT_EQ(s.id[i], in.id[idx[i]]);
    EXPECT_EQ(s.z[i], in.z[idx[i]]);
    EXPECT_EQ(s.radius[i], in.radius[idx[i]]);
    if (i == 0) continue;
    ASSERT_LE(key[i - 1], key[i]) << "index " << i;
    if (key[i - 1] == key[i]) {
      EXPECT_LT(idx[i - 1], idx[i]) << "index " << i;
    }
  }
  EXPECT_GT(moved, s.size() / 2);  // the shuffled order was changed, not kept
  EXPECT_EQ(plain.input_index()[5], 5u);
  // Outputs are in the input order, whatever the internal one.
  const particles::Snapshot snap = sorted.snapshot();
  EXPECT_EQ(snap.id, in.id);
  EXPECT_EQ(snap.radius_m, in.radius);
  for (std::size_t o = 0; o < in.size(); ++o)
    EXPECT_EQ(snap.position_m[o], Eigen::Vector3d(in.x[o], in.y[o], in.z[o]));
  const ParticleState back = sorted.state_in_input_order();
  EXPECT_EQ(back.id, in.id);
  EXPECT_EQ(back.x, in.x);
  EXPECT_EQ(back.vz, in.vz);
  EXPECT_EQ(back.mass, in.mass);
  // The contacts of the setup forces: the rows an engine that never sorted writes, in its
  // order, with the same forces (to rounding: the pair may be evaluated from its other side).
  const particles::Contacts a = plain.contacts(), b = sorted.contacts();
  ASSERT_GT(a.id_i.size(), 200u);
  EXPECT_EQ(a.id_i, b.id_i);
  EXPECT_EQ(a.id_j, b.id_j);
  EXPECT_EQ(a.wall_mesh_id, b.wall_mesh_id);
  double fmax = 0.0, worst = 0.0;
  for (std::size_t r = 0; r < a.id_i.size() && r < b.id_i.size(); ++r) {
    fmax = std::max(fmax, a.force_on_i_n[r].norm());
    worst = std::max(worst, (a.force_on_i_n[r] - b.force_on_i_n[r]).norm());
    EXPECT_LT((a.contact_point_m[r] - b.contact_point_m[r]).norm(), 1e-15) << "row " << r;
  }
  EXPECT_LE(worst, 1e-12 * fmax);
}

TEST(DemSort, ARunThatSortsAtEveryRebuildFollowsTheUnsortedOne) {
  // A bed still settling (particles moving, lists rebuilt, friction springs loaded): sorted at
  // every rebuild, it moves as the unsorted engine does, to far below a nanometre.
  const ParticleState in = shuffled_bed(2500);
  Engine plain(bed_params(0), in);
  Engine sorted(bed_params(1), in);
  plain.prime();
  sorted.prime();
  // An external force as the gas coupling sets one (indexed as state(), after the prime's
  // sort), a different one per particle: the sorts must carry it along with the particles.
  for (Engine* e : {&plain, &sorted}) {
    const ParticleState& s = e->state();
    std::vector<double> f(3 * s.size()), d(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double id = static_cast<double>(s.id[i]);
      f[3 * i] = 0.5 * s.mass[i] * 9.81 * std::sin(id);
      f[3 * i + 2] = 0.3 * s.mass[i] * 9.81 * std::cos(id);
      d[i] = 1e-3 * s.mass[i] * (1.0 + std::sin(0.7 * id));
    }
    e->set_external_force(std::move(f), std::move(d));
  }
  const std::vector<std::uint32_t> after_prime = sorted.input_index();
  const std::int64_t builds0 = sorted.lists().builds;
  for (int k = 0; k < 400; ++k) {
    plain.step();
    sorted.step();
  }
  EXPECT_GT(sorted.lists().builds - builds0, 5);  // rebuilds happened, each one sorting
  EXPECT_NE(sorted.input_index(), after_prime);   // and they moved particles again
  EXPECT_EQ(plain.lists().builds, sorted.lists().builds);
  bool springs = false;
  for (double v : sorted.lists().pair_shear) springs = springs || v != 0.0;
  EXPECT_TRUE(springs);
  const particles::Snapshot a = plain.snapshot(), b = sorted.snapshot();
  ASSERT_EQ(a.id, b.id);
  double worst = 0.0, vworst = 0.0, vmax = 0.0;
  for (std::size_t o = 0; o < a.id.size(); ++o) {
    worst = std::max(worst, (a.position_m[o] - b.position_m[o]).norm() / a.position_m[o].norm());
    vworst = std::max(vworst, (a.velocity_m_per_s[o] - b.velocity_m_per_s[o]).norm());
    vmax = std::max(vmax, a.velocity_m_per_s[o].norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(vworst, 1e-6 * vmax);
  EXPECT_GT(vmax, 1e-3);  // the bed was moving
}

TEST(DemSort, SettledBedWeighsItsWeightWithSorting) {
  ParticleState s;
  std::mt19937_64 rng(3);
  EngineParams p = bed_params(100);
  pour_layer(s, LayerSpec{0, 0.58e-3, 0.1, 6000.0, 0.004, 0.6}, p.container, 0.0, rng);
  Engine e(p, s);
  e.prime();
  for (int k = 0; k < 25000; ++k) e.step();
  double weight = 0.0;
  for (double m : e.state().mass) weight += m * 9.81;
  double fz = 0.0;
  const int samples = 2000;
  for (int k = 0; k < samples; ++k) {
    e.step(true);
    for (const auto& w : e.diagnostics().wall_force) fz += w[2];
  }
  fz /= samples;
  EXPECT_NEAR(-fz, weight, 0.01 * weight);
  EXPECT_LT(e.kinetic_energy(), 1e-3 * weight * 0.004);
}

TEST(DemSort, HeadOnRestitutionWithTheParticlesSwapped) {
  // Two spheres approaching along z, the upper one given first: every rebuild sorts, so inside
  // the engine the lower one comes first and the pair is evaluated from its other side.
  const double r = 0.58e-3, m = sphere_mass(r, 6000.0), v = 0.5;
  for (double e : {0.3, 0.98}) {
    const PairConstants pc = make_pair_constants({5e6, 0.2}, {5e6, 0.2}, e, 0.3, 0.0);
    const double dt = hertz_contact_time(0.5 * m, 0.5 * r, pc.e_star, v) / 2000.0;
    EngineParams p = free_space_params(e, 0.3, dt);
    p.sort_interval = 1;
    ParticleState s;
    s.push(1, 0, 0.05, 0.05, 0.05 + r + 1.5e-4, r, m);  // upper, one cell up
    s.push(2, 0, 0.05, 0.05, 0.05 - r - 1.5e-4, r, m);  // lower
    s.vz[0] = -0.5 * v;
    s.vz[1] = 0.5 * v;
    Engine eng(p, s);
    eng.prime();
    EXPECT_EQ(eng.input_index()[0], 1u);  // the lower one first
    for (int k = 0; k < 200000; ++k) {
      eng.step();
      const particles::Snapshot snap = eng.snapshot();
      if (snap.velocity_m_per_s[0].z() > snap.velocity_m_per_s[1].z() &&
          snap.position_m[0].z() - snap.position_m[1].z() > 2.0 * r)
        break;  // apart again and separating
    }
    const particles::Snapshot snap = eng.snapshot();
    ASSERT_EQ(snap.id, (std::vector<std::int64_t>{1, 2}));
    const double measured = (snap.velocity_m_per_s[0].z() - snap.velocity_m_per_s[1].z()) / v;
    EXPECT_NEAR(measured, e, 0.01 * e) << "e = " << e;
  }
}

TEST(DemSort, ListsAndSpringsFollowThePermutation) {
  // P (index 0) touches Q (index 1) across a cell boundary, P in the upper cell; R (index 2)
  // lies on the floor far away along x, in Q's layer of cells. Sorted: Q, R, P. The pair (P, Q)
  // becomes (2, 0), so it is stored under Q with its spring negated; R's wall spring moves with R.
  const double r = 0.5e-3, skin = 2e-4, cell = 2.0 * r + skin;
  const EngineParams p = free_space_params(0.3, 0.3, 1e-6);
  Container c(p.container);
  ParticleState s;
  const double zr = r;  // R on the floor: the lowest particle, where the grid starts
  s.push(1, 0, 0.02, 0.05, zr + cell + 0.9 * r, r, 1e-6);  // P
  s.push(2, 0, 0.02, 0.05, zr + cell - 0.9 * r, r, 1e-6);  // Q
  s.push(3, 0, 0.05, 0.05, zr, r, 1e-6);                   // R
  NeighborList l;
  l.build(s, c, 0.0, skin);
  ASSERT_EQ(l.pair_offset, (std::vector<std::size_t>{0, 1, 1, 1}));
  ASSERT_EQ(l.pair_j[0], 1u);
  ASSERT_EQ(l.wall_offset[3] - l.wall_offset[2], 1u);  // R and the floor
  l.pair_shear = {1e-6, -2e-6, 3e-6};
  l.wall_shear[3 * l.wall_offset[2]] = 4e-6;
  l.wall_shear[3 * l.wall_offset[2] + 1] = 5e-6;
  l.build(s, c, 0.0, skin, 1, true);
  EXPECT_EQ(l.moved_from, (std::vector<std::uint32_t>{1, 2, 0}));
  EXPECT_EQ(s.id, (std::vector<std::int64_t>{2, 3, 1}));
  EXPECT_EQ(s.z[2], zr + cell + 0.9 * r);
  EXPECT_EQ(l.pair_offset, (std::vector<std::size_t>{0, 1, 1, 1}));
  ASSERT_EQ(l.pairs(), 1u);
  EXPECT_EQ(l.pair_j[0], 2u);
  EXPECT_EQ(l.pair_shear, (std::vector<double>{-1e-6, 2e-6, -3e-6}));
  ASSERT_EQ(l.wall_offset[2] - l.wall_offset[1], 1u);
  EXPECT_EQ(l.wall_shear[3 * l.wall_offset[1]], 4e-6);
  EXPECT_EQ(l.wall_shear[3 * l.wall_offset[1] + 1], 5e-6);
  // A build without sort keeps the order and reports no permutation.
  l.build(s, c, 0.0, skin);
  EXPECT_TRUE(l.moved_from.empty());
  EXPECT_EQ(l.pair_shear, (std::vector<double>{-1e-6, 2e-6, -3e-6}));
}

TEST(DemSort, RestoredSortingEngineIsBitIdentical) {
  const ParticleState in = shuffled_bed(1500);
  Engine a(bed_params(20), in);
  a.prime();
  for (int k = 0; k < 300; ++k) a.step();
  ByteWriter w;
  a.save(w);
  const std::vector<std::uint32_t> at_save = a.input_index();
  for (int k = 0; k < 600; ++k) a.step(k % 100 == 0);
  EXPECT_NE(a.input_index(), at_save);  // sorts after the save moved particles
  Engine b(a.params(), ParticleState{});
  ByteReader r{w.buf, 0, "saved"};
  b.restore(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(b.input_index(), at_save);
  for (int k = 0; k < 600; ++k) b.step(k % 100 == 0);
  EXPECT_EQ(a.input_index(), b.input_index());
  EXPECT_EQ(a.state().x, b.state().x);
  EXPECT_EQ(a.state().vz, b.state().vz);
  EXPECT_EQ(a.state().wy, b.state().wy);
  EXPECT_EQ(a.lists().pair_shear, b.lists().pair_shear);
  EXPECT_EQ(a.lists().builds, b.lists().builds);
  EXPECT_EQ(a.snapshot().position_m, b.snapshot().position_m);
  // An input order that is not a permutation is refused (its last entry made a duplicate).
  std::string bad = w.buf;
  const std::size_t last = bad.size() - 8 - 4;
  std::memcpy(bad.data() + last, bad.data() + last - 4, 4);
  ByteReader rb{bad, 0, "saved"};
  Engine c(a.params(), ParticleState{});
  EXPECT_INPUT_ERROR(c.restore(rb),
                     "saved: checkpoint holds an input order that is not a permutation");
  // A stream of an older checkpoint (no order): the identity.
  const std::string old = w.buf.substr(0, w.buf.size() - 8 - 8 - 4 * in.size());
  ByteReader ro{old, 0, "saved"};
  Engine d(a.params(), ParticleState{});
  d.restore(ro, false);
  EXPECT_TRUE(ro.at_end());
  EXPECT_EQ(d.input_index()[7], 7u);
}

}  // namespace
}  // namespace fingering::dem

// Validation on many-particle systems: energy conservation of frictionless elastic spheres,
// a settled bed whose weight the walls carry, neighbour lists against brute force, determinism
// and the engine's save/restore.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "fingering/core/error.hpp"
#include "fingering/dem/bytes.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/dem/insertion.hpp"
#include "fingering/testing/input_error.hpp"
#include "test_helpers.hpp"

namespace fingering::dem {
namespace {

using testing::sphere_mass;

TEST(DemEnergy, FrictionlessElasticSpheresConserveEnergy) {
  // 27 spheres with random velocities in a closed 6 mm box, no gravity, e = 1, mu = 0.
  EngineParams p = testing::free_space_params(1.0, 0.0, 0.0);
  p.container.width = p.container.depth = p.container.height = 0.006;
  const double r = 0.58e-3, m = sphere_mass(r, 6000.0);
  p.dt = 0.02 * rayleigh_time(r, 6000.0, p.wall_material);
  ParticleState s;
  std::mt19937_64 rng(7);
  int id = 1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        s.push(id++, 0, 0.001 + 0.002 * i, 0.001 + 0.002 * j, 0.001 + 0.002 * k, r, m);
        const std::size_t n = s.size() - 1;
        s.vx[n] = 0.2 * (2 * uniform01(rng) - 1);
        s.vy[n] = 0.2 * (2 * uniform01(rng) - 1);
        s.vz[n] = 0.2 * (2 * uniform01(rng) - 1);
      }
  Engine e(p, s);
  e.prime();
  const double e0 = e.kinetic_energy() + e.potential_energy();
  double worst = 0.0;
  std::size_t collisions_seen = 0;
  for (int k = 1; k <= 100000; ++k) {
    const bool rec = k % 100 == 0;
    e.step(rec);
    if (rec) {
      worst = std::max(worst, std::fabs(e.kinetic_energy() + e.potential_energy() - e0) / e0);
      const Diagnostics d = e.diagnostics();
      collisions_seen += d.contacts + d.wall_contacts;
    }
  }
  EXPECT_GT(collisions_seen, 10u);  // the test exercises contacts
  EXPECT_LT(worst, 1e-4);
}

// A bed of ~250 heavy beads poured into a 6 x 6 mm box and settled.
Engine settled_bed(int threads,
                   std::uint64_t seed,
                   std::int64_t steps,
                   ContactIsa isa = ContactIsa::kAuto) {
  EngineParams p = testing::free_space_params(0.3, 0.3, 1e-5);
  p.container.width = 0.008;
  p.container.depth = 0.006;
  p.container.height = 0.05;
  p.container.lid = false;
  p.gravity = 9.81;
  p.threads = threads;
  p.min_parallel_particles = 0;  // exercise the threaded force sum on this small bed
  p.contact_isa = isa;
  ParticleState s;
  std::mt19937_64 rng(seed);
  LayerSpec spec{0, 0.58e-3, 0.1, 6000.0, 0.004, 0.6};
  pour_layer(s, spec, p.container, 0.0, rng);
  Engine e(p, s);
  e.prime();
  for (std::int64_t k = 0; k < steps; ++k) e.step();
  return e;
}

TEST(SettledBed, WallsCarryTheWeight) {
  Engine e = settled_bed(2, 3, 25000);
  double weight = 0.0;
  for (double m : e.state().mass) weight += m * 9.81;
  ASSERT_GT(e.state().size(), 100u);
  double fz = 0.0;
  const int samples = 2000;
  for (int k = 0; k < samples; ++k) {
    e.step(true);
    const Diagnostics d = e.diagnostics();
    for (const auto& w : d.wall_force) fz += w[2];
  }
  fz /= samples;
  // The walls are pushed down with the bed's weight (bottom, plus friction on the side walls).
  EXPECT_NEAR(-fz, weight, 0.01 * weight);
  EXPECT_LT(e.kinetic_energy(), 1e-3 * weight * 0.004);  // at rest: KE << m g h
}

TEST(DemNeighborList, FindsEveryContactFoundByBruteForce) {
  for (bool periodic : {false, true}) {
    ContainerGeometry g;
    g.width = 0.01;
    g.depth = 0.004;
    g.height = 0.01;
    g.periodic_x = periodic;
    Container c(g);
    ParticleState s;
    std::mt19937_64 rng(11);
    for (int i = 0; i < 400; ++i) {
      const double r = 0.0004 * (1 + 0.2 * uniform01(rng));
      s.push(i + 1,
             0,
             g.width * uniform01(rng),
             g.depth * uniform01(rng),
             g.height * uniform01(rng),
             r,
             1e-6);
    }
    const double skin = 1e-4;
    NeighborList l;
    l.build(s, c, 0.0, skin);
    std::size_t brute = 0, listed = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        double dx = s.x[i] - s.x[j];
        if (periodic) dx -= g.width * std::round(dx / g.width);
        const double d = std::sqrt(dx * dx + (s.y[i] - s.y[j]) * (s.y[i] - s.y[j]) +
                                   (s.z[i] - s.z[j]) * (s.z[i] - s.z[j]));
        if (d < s.radius[i] + s.radius[j] + skin) {
          ++brute;
          const auto b = l.pair_j.begin() + static_cast<std::ptrdiff_t>(l.pair_offset[i]);
          const auto end = l.pair_j.begin() + static_cast<std::ptrdiff_t>(l.pair_offset[i + 1]);
          EXPECT_TRUE(std::binary_search(b, end, static_cast<std::uint32_t>(j))) << i << " " << j;
        }
      }
    }
    listed = l.pairs();
    EXPECT_EQ(listed, brute) << "periodic " << periodic;
    EXPECT_GT(brute, 100u);
  }
}

bool same_state(const ParticleState& a, const ParticleState& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.vx == b.vx && a.vy == b.vy && a.vz == b.vz &&
         a.wx == b.wx && a.wy == b.wy && a.wz == b.wz && a.fx == b.fx && a.fz == b.fz;
}

TEST(DemDeterminism, SameSeedAndThreadsGiveIdenticalStates) {
  const Engine a = settled_bed(2, 5, 3000);
  const Engine b = settled_bed(2, 5, 3000);
  EXPECT_TRUE(same_state(a.state(), b.state()));
  const Engine c = settled_bed(2, 6, 3000);
  EXPECT_FALSE(same_state(a.state(), c.state()));
}

TEST(DemContactIsa, BuildsAgreeAsDocumented) {
  // The portable contact loop, its AVX2 build without FMA and the vector loops (4 and 8
  // contacts at a time) do the same roundings: identical states. With FMA the roundings may
  // differ (a different state, as documented; whether they do depends on the compiler
  // contracting a*b+c, which the sanitizer build at -O1 does not), but the physics does not:
  // after 1500 steps of the pour the positions agree to far below a nanometre.
  const Engine p = settled_bed(1, 5, 1500, ContactIsa::kPortable);
  EXPECT_EQ(p.contact_isa(), ContactIsa::kPortable);
  if (resolve_contact_isa(ContactIsa::kAvx2) != ContactIsa::kAvx2) GTEST_SKIP() << "no AVX2";
  for (ContactIsa isa : {ContactIsa::kAvx2, ContactIsa::kAvx2x4, ContactIsa::kAvx512x8}) {
    if (resolve_contact_isa(isa) != isa) continue;  // a CPU without AVX-512
    const Engine a = settled_bed(1, 5, 1500, isa);
    EXPECT_EQ(a.contact_isa(), isa);
    EXPECT_TRUE(same_state(p.state(), a.state())) << contact_isa_name(isa);
  }
  EXPECT_NE(resolve_contact_isa(ContactIsa::kAuto), ContactIsa::kPortable);
  if (resolve_contact_isa(ContactIsa::kAvx2Fma) != ContactIsa::kAvx2Fma) GTEST_SKIP() << "no FMA";
  const Engine f = settled_bed(1, 5, 1500, ContactIsa::kAvx2Fma);
  const Engine f2 = settled_bed(1, 5, 1500, ContactIsa::kAvx2Fma);
  EXPECT_TRUE(same_state(f.state(), f2.state()));
  double worst = 0.0;
  for (std::size_t i = 0; i < p.state().size(); ++i)
    worst = std::max({worst,
                      std::fabs(p.state().x[i] - f.state().x[i]),
                      std::fabs(p.state().y[i] - f.state().y[i]),
                      std::fabs(p.state().z[i] - f.state().z[i])});
  EXPECT_LT(worst, 1e-9) << "m";  // measured 4e-17 m
}

// A binary bed (two materials, so the vector loops gather per-pair constants) in a container
// periodic in x (wrapped pairs) on 2 threads, poured and stepped with record steps.
Engine binary_periodic_bed(ContactIsa isa,
                           double rolling,
                           std::vector<particles::Contacts>* rec,
                           bool limit_force = false) {
  EngineParams p = testing::free_space_params(0.3, 0.3, 1e-5);
  p.species = {SpeciesInfo{1, 2500.0, Material{5e6, 0.2}},
               SpeciesInfo{2, 6000.0, Material{2e7, 0.3}}};
  p.container.width = 0.008;
  p.container.depth = 0.004;
  p.container.height = 0.05;
  p.container.lid = false;
  p.container.periodic_x = true;
  p.gravity = 9.81;
  p.rolling_friction = rolling;
  p.limit_force = limit_force;
  p.threads = 2;
  p.min_parallel_particles = 0;
  p.contact_isa = isa;
  ParticleState s;
  std::mt19937_64 rng(21);
  pour_layer(s, LayerSpec{0, 0.5e-3, 0.1, 2500.0, 0.003, 0.6}, p.container, 0.0, rng);
  double top = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.z[i] + s.radius[i]);
  pour_layer(s, LayerSpec{1, 0.3e-3, 0.1, 6000.0, 0.002, 0.6}, p.container, top, rng);
  Engine e(p, s);
  e.prime();
  for (int k = 1; k <= 4000; ++k) {
    const bool record = k % 500 == 0;
    e.step(record);
    if (record && rec != nullptr) rec->push_back(e.contacts());
  }
  return e;
}

TEST(DemContactIsa, VectorLoopsGiveThePortableResultsBitForBit) {
  std::vector<particles::Contacts> ref;
  const Engine p = binary_periodic_bed(ContactIsa::kPortable, 0.0, &ref);
  std::size_t wrapped = 0, contacts = 0;
  for (const auto& c : ref) {
    contacts += c.id_i.size();
    for (auto w : c.periodic) wrapped += w;
  }
  ASSERT_GT(contacts, 1000u);  // the bed is in contact
  ASSERT_GT(wrapped, 10u);     // and across the periodic boundary
  for (ContactIsa isa : {ContactIsa::kAvx2x4, ContactIsa::kAvx512x8}) {
    if (resolve_contact_isa(isa) != isa) continue;
    std::vector<particles::Contacts> got;
    const Engine v = binary_periodic_bed(isa, 0.0, &got);
    EXPECT_TRUE(same_state(p.state(), v.state())) << contact_isa_name(isa);
    ASSERT_EQ(got.size(), ref.size());
    for (std::size_t r = 0; r < ref.size(); ++r) {
      EXPECT_EQ(got[r].id_j, ref[r].id_j);
      EXPECT_EQ(got[r].periodic, ref[r].periodic);
      EXPECT_EQ(got[r].force_on_i_n, ref[r].force_on_i_n)
          << contact_isa_name(isa) << " record " << r;
    }
    EXPECT_EQ(v.diagnostics().max_overlap, p.diagnostics().max_overlap);
    EXPECT_EQ(v.diagnostics().wall_force, p.diagnostics().wall_force);
  }
  // limitForce clips the normal force in the vector lanes exactly as in the scalar law.
  const Engine pl = binary_periodic_bed(ContactIsa::kPortable, 0.0, nullptr, true);
  EXPECT_FALSE(same_state(pl.state(), p.state()));  // the clipping acted
  for (ContactIsa isa : {ContactIsa::kAvx2x4, ContactIsa::kAvx512x8}) {
    if (resolve_contact_isa(isa) != isa) continue;
    const Engine vl = binary_periodic_bed(isa, 0.0, nullptr, true);
    EXPECT_TRUE(same_state(pl.state(), vl.state())) << contact_isa_name(isa) << " limit_force";
  }
  // Rolling friction is not vectorised: the engine runs the scalar AVX2 loop instead, with the
  // same results.
  if (resolve_contact_isa(ContactIsa::kAvx2x4) != ContactIsa::kAvx2x4) GTEST_SKIP() << "no AVX2";
  const Engine pr = binary_periodic_bed(ContactIsa::kPortable, 0.05, nullptr);
  const Engine vr = binary_periodic_bed(ContactIsa::kAvx2x4, 0.05, nullptr);
  EXPECT_EQ(vr.contact_isa(), ContactIsa::kAvx2);
  EXPECT_TRUE(same_state(pr.state(), vr.state()));
  EXPECT_FALSE(same_state(pr.state(), p.state()));  // rolling friction acted
}

TEST(DemSave, RestoredEngineIsBitIdentical) {
  Engine a = settled_bed(2, 9, 2000);
  ByteWriter w;
  a.save(w);
  for (int k = 0; k < 1500; ++k) a.step(k % 100 == 0);
  Engine b(a.params(), ParticleState{});
  ByteReader r{w.buf, 0, "saved"};
  b.restore(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(b.step_count(), 2000);
  for (int k = 0; k < 1500; ++k) b.step(k % 100 == 0);
  EXPECT_TRUE(same_state(a.state(), b.state()));
  EXPECT_EQ(a.lists().builds, b.lists().builds);
  // Cut short, the stream is refused with the reader's name.
  const std::string cut = w.buf.substr(0, w.buf.size() / 2);
  ByteReader short_r{cut, 0, "saved"};
  Engine c(a.params(), ParticleState{});
  EXPECT_INPUT_ERROR(c.restore(short_r), "saved: checkpoint is truncated");
  // A species the engine does not have is refused.
  ByteWriter w1;
  {
    Engine d = settled_bed(1, 9, 10);
    d.state().species[0] = 7;
    d.save(w1);
  }
  ByteReader r1{w1.buf, 0, "saved"};
  Engine f(a.params(), ParticleState{});
  EXPECT_INPUT_ERROR(f.restore(r1), "saved: checkpoint names an unknown species");
}

}  // namespace
}  // namespace fingering::dem

// Validation of the contact law against contact mechanics: head-on restitution and Hertz
// contact time, oblique impacts on a wall in the sliding and rolling regimes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fingering/dem/contact_law.hpp"
#include "fingering/dem/engine.hpp"
#include "test_helpers.hpp"

namespace fingering::dem {
namespace {

using testing::free_space_params;
using testing::sphere_mass;

struct HeadOn {
  double restitution;   // measured: separation / approach speed
  double contact_time;  // s
};

// Two 1.16 mm, 6000 kg/m^3 spheres approaching along x at relative speed v.
HeadOn head_on(double e, double v) {
  const double r = 0.58e-3, rho = 6000.0, m = sphere_mass(r, rho);
  const PairConstants pc = make_pair_constants({5e6, 0.2}, {5e6, 0.2}, e, 0.3, 0.0);
  const double tc = hertz_contact_time(0.5 * m, 0.5 * r, pc.e_star, v);
  const double dt = tc / 4000.0;
  ParticleState s;
  s.push(1, 0, 0.05 - r - 1e-6, 0.05, 0.05, r, m);
  s.push(2, 0, 0.05 + r + 1e-6, 0.05, 0.05, r, m);
  s.vx[0] = 0.5 * v;
  s.vx[1] = -0.5 * v;
  Engine eng(free_space_params(e, 0.3, dt), s);
  eng.prime();
  const ParticleState& st = eng.state();
  std::int64_t in_contact = 0;
  bool touched = false;
  for (int k = 0; k < 40000; ++k) {
    eng.step();
    const bool touching = st.x[1] - st.x[0] < st.radius[0] + st.radius[1];
    if (touching) {
      touched = true;
      ++in_contact;
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  return {(st.vx[1] - st.vx[0]) / v, static_cast<double>(in_contact) * dt};
}

TEST(HeadOnCollision, RestitutionWithinOnePercent) {
  for (double e : {0.06, 0.3, 0.66, 0.98}) {
    for (double v : {0.05, 0.5}) {
      const HeadOn h = head_on(e, v);
      EXPECT_NEAR(h.restitution, e, 0.01 * e) << "e = " << e << ", v = " << v;
    }
  }
}

TEST(HeadOnCollision, ContactTimeMatchesHertzForElasticSpheres) {
  const double r = 0.58e-3, m = sphere_mass(r, 6000.0);
  const PairConstants pc = make_pair_constants({5e6, 0.2}, {5e6, 0.2}, 1.0, 0.3, 0.0);
  for (double e : {1.0, 0.98}) {
    for (double v : {0.05, 0.5}) {
      const double theory = hertz_contact_time(0.5 * m, 0.5 * r, pc.e_star, v);
      const HeadOn h = head_on(e, v);
      EXPECT_NEAR(h.contact_time, theory, 0.03 * theory) << "e = " << e << ", v = " << v;
      if (e == 1.0) {
        EXPECT_NEAR(h.restitution, 1.0, 1e-3);
      }
    }
  }
}

struct Oblique {
  double vt, vn, omega;  // after the impact (tangential along x, normal along z, spin about y)
  double max_pull;       // largest attractive normal force of the wall on the sphere, N (>= 0)
};

// A sphere without spin hits the bottom wall with normal speed vn0 and tangential speed vt0.
Oblique oblique(double e, double mu, double vn0, double vt0, bool limit_force = false) {
  const double r = 0.58e-3, m = sphere_mass(r, 6000.0);
  const PairConstants pc = make_pair_constants({5e6, 0.2}, {5e6, 0.2}, e, mu, 0.0);
  const double tc = hertz_contact_time(m, r, pc.e_star, vn0);
  const double dt = tc / 4000.0;
  ParticleState s;
  s.push(1, 0, 0.05, 0.05, r + 1e-7, r, m);
  s.vx[0] = vt0;
  s.vz[0] = -vn0;
  EngineParams params = free_space_params(e, mu, dt);
  params.limit_force = limit_force;
  Engine eng(params, s);
  eng.prime();
  const ParticleState& st = eng.state();
  bool touched = false;
  double max_pull = 0.0;
  const auto bottom = static_cast<std::size_t>(WallId::kBottom);
  for (int k = 0; k < 40000; ++k) {
    eng.step(true);
    // The force ON the floor is along -z while the floor pushes the sphere up.
    max_pull = std::max(max_pull, eng.diagnostics().wall_force[bottom][2]);
    if (st.z[0] < r)
      touched = true;
    else if (touched)
      break;
  }
  EXPECT_TRUE(touched);
  return {st.vx[0], st.vz[0], st.wy[0], max_pull};
}

TEST(ObliqueImpact, SlidingRegimeFollowsCoulomb) {
  // Sliding throughout when vt0 / vn0 > 7/2 mu (1 + e): the tangential impulse is mu times the
  // normal one, so vt = vt0 - mu (vn0 + vn) and w r = 5/2 mu (vn0 + vn) (I = 2/5 m r^2).
  const double e = 0.9, mu = 0.3, vn0 = 0.2, vt0 = 0.6, r = 0.58e-3;
  const Oblique o = oblique(e, mu, vn0, vt0);
  const double jn = vn0 + o.vn;  // normal impulse / m, from the measured rebound
  EXPECT_NEAR(o.vn / vn0, e, 0.01 * e);
  EXPECT_NEAR(o.vt, vt0 - mu * jn, 0.01 * mu * jn);
  // The contact radius is r - delta/2 (as in LIGGGHTS), so the lever arm is about 1 % short.
  EXPECT_NEAR(o.omega * r, 2.5 * mu * jn, 0.02 * 2.5 * mu * jn);
  EXPECT_GT(o.omega, 0.0);  // sliding along +x on the floor spins the sphere about +y
}

TEST(ObliqueImpact, LimitForceRemovesTheAttractiveEndOfADampedContact) {
  // Without limitForce the dashpot pulls the sphere back at the end of a strongly damped contact
  // (F_n < 0) while the friction still acts with mu |F_n|: more tangential impulse per normal
  // impulse than Coulomb's mu, the more the lower e (issue 20: 1.44x at e = 0.3, 2.33x at
  // e = 0.06, sliding throughout: vt0 / vn0 = 3 above 7/2 mu (1 + e)). With it, F_n >= 0: no pull,
  // a faster rebound, and a smaller excess. The excess that remains comes from the tangential
  // dashpot, which the history model adds on top of the spring whenever the spring is inside the
  // Coulomb cone (LIGGGHTS' tangential_model_history does the same).
  const double mu = 0.3, vn0 = 0.2, vt0 = 0.6;
  for (double e : {0.06, 0.3}) {
    const Oblique off = oblique(e, mu, vn0, vt0, false);
    const Oblique on = oblique(e, mu, vn0, vt0, true);
    const double ratio_off = (vt0 - off.vt) / (mu * (vn0 + off.vn));
    const double ratio_on = (vt0 - on.vt) / (mu * (vn0 + on.vn));
    EXPECT_GT(off.max_pull, 0.0) << "e = " << e;
    EXPECT_EQ(on.max_pull, 0.0) << "e = " << e;
    EXPECT_GT(on.vn, off.vn) << "e = " << e;
    EXPECT_GT(ratio_off, 1.3) << "e = " << e;
    EXPECT_LT(ratio_on, ratio_off - 0.15) << "e = " << e;
    std::printf(
        "e = %.2f: J_t / (mu J_n) = %.3f without limitForce, %.3f with; rebound speed "
        "/ approach %.3f without, %.3f with\n",
        e,
        ratio_off,
        ratio_on,
        off.vn / vn0,
        on.vn / vn0);
  }
}

TEST(ObliqueImpact, RollingRegimeEndsNearTheRigidBodyLimit) {
  // Below the sliding threshold friction stops the slip: for a rigid Coulomb contact the sphere
  // leaves rolling, vt = 5/7 vt0, w r = vt. With the Mindlin spring and strong damping (e = 0.3)
  // the slip velocity at the end is small; angular momentum about the contact point is
  // conserved in any regime: m vt r + I w = m vt0 r.
  const double e = 0.3, mu = 0.5, vn0 = 0.2, vt0 = 0.1, r = 0.58e-3;
  ASSERT_LT(vt0 / vn0, 3.5 * mu * (1 + e));
  const Oblique o = oblique(e, mu, vn0, vt0);
  EXPECT_NEAR(o.vt + 0.4 * o.omega * r, vt0, 0.02 * vt0);
  EXPECT_NEAR(o.vt, 5.0 / 7.0 * vt0, 0.1 * vt0);
  EXPECT_LT(std::fabs(o.vt - o.omega * r), 0.15 * vt0);
}

}  // namespace
}  // namespace fingering::dem

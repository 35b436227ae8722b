#pragma once
// Contact law: Hertz normal force, Mindlin tangential spring with history and the Coulomb limit,
// viscous damping from the restitution coefficient, optional constant directional torque rolling
// friction. The same formulas, in the same order, as LIGGGHTS-PUBLIC 3.8
//   pair_style gran model hertz tangential history [rolling_friction cdt]
// (src/normal_model_hertz.h, src/tangential_model_history.h, src/surface_model_default.h,
// src/rolling_model_cdt.h, src/global_properties.cpp); docs/generator.md lists them with sources.
// Walls are particles of infinite radius: R* = R_i, m* = m_i, contact radius of j = 0.
#include <cmath>
#include <limits>

namespace fingering::dem {

/// Elastic and dissipative properties of one material (a species or the walls).
struct Material {
  double youngs_modulus_pa = 5e6;
  double poisson_ratio = 0.2;
};

/// Constants of one material pair, precomputed once (global_properties.cpp).
struct PairConstants {
  double e_star = 0.0;    ///< E* = 1 / [(1-nu_i^2)/E_i + (1-nu_j^2)/E_j]
  double g_star = 0.0;    ///< G* = 1 / [2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j]
  double damp = 0.0;      ///< -2 beta, beta = ln e / sqrt(ln^2 e + pi^2) (>= 0); gamma = damp
                          ///< sqrt(5/6) sqrt(S m*) (the sqrt(5/6) is in gn/gt_factor)
  double friction = 0.0;  ///< Coulomb coefficient mu
  double rolling = 0.0;   ///< rolling friction coefficient (cdt), 0: off
  /// Least normal force: 0 with LIGGGHTS' `limitForce on` (a damped contact that separates fast
  /// pulls back at its end: clipped, and the Coulomb limit mu |F_n| of that step is 0), -inf
  /// with its default `limitForce off` (no clipping; F_n < -inf is never true).
  double fn_floor = -std::numeric_limits<double>::infinity();
  // Factors of the hot loop, so that a contact needs two square roots for its stiffness and
  // damping instead of three (k_n, k_t scale with sqrt(R* delta); gamma_n, gamma_t with
  // sqrt(sqrt(R* delta) m*)).
  double kn_factor = 0.0;  ///< 4/3 E*
  double kt_factor = 0.0;  ///< 8 G*
  double gn_factor = 0.0;  ///< damp sqrt(5/6) sqrt(2 E*)
  double gt_factor = 0.0;  ///< damp sqrt(5/6) sqrt(8 G*)
};

PairConstants make_pair_constants(const Material& a,
                                  const Material& b,
                                  double restitution,
                                  double friction,
                                  double rolling,
                                  bool limit_force = false);

/// Result of one contact evaluation: force on i (normal + tangential), the vector
/// tor = n x F_t (torque on i is -c_i tor, on j -c_j tor) and the normal force magnitude.
struct ContactForce {
  double fx, fy, fz;
  double torx, tory, torz;
  double fn;  ///< signed normal force (k_n delta - gamma_n v_n), N
  double kn;  ///< normal stiffness k_n at this overlap, N/m
};

/// One contact. (nx,ny,nz): unit normal from j to i; delta > 0: overlap; (vrx..): v_i - v_j;
/// (wrx..): c_i w_i + c_j w_j with contact radii c = R - delta/2 (c_j = 0 for a wall);
/// reff, meff: R*, m*; shear: tangential spring (history), updated in place; dt: time step.
/// Always inlined: called out of line (15 arguments, a returned struct) the call itself cost a
/// quarter of the contact's instructions (callgrind, docs/performance.md).
[[gnu::always_inline]] inline ContactForce hertz_mindlin(const PairConstants& pc,
                                                         double nx,
                                                         double ny,
                                                         double nz,
                                                         double delta,
                                                         double vrx,
                                                         double vry,
                                                         double vrz,
                                                         double wrx,
                                                         double wry,
                                                         double wrz,
                                                         double reff,
                                                         double meff,
                                                         double* shear,
                                                         double dt) {
  // LIGGGHTS: S_n = 2 E* sqrt(R* delta), S_t = 8 G* sqrt(R* delta), k_n = 4/3 E* sqrt(R* delta),
  // k_t = S_t, gamma = -2 sqrt(5/6) beta sqrt(S m*). sqrt(S m*) = sqrt(2E* or 8G*) sqrt(sqrt(R*
  // delta) m*): the constant square roots are in pc (make_pair_constants), one root is shared.
  const double sqrtval = std::sqrt(reff * delta);
  const double sqrt_sm = std::sqrt(sqrtval * meff);
  const double kn = pc.kn_factor * sqrtval;
  const double kt = pc.kt_factor * sqrtval;
  const double gamman = pc.gn_factor * sqrt_sm;
  const double gammat = pc.gt_factor * sqrt_sm;
  // Normal: Hertz spring + dashpot, clipped at fn_floor (LIGGGHTS' limitForce; off: -inf).
  const double vn = vrx * nx + vry * ny + vrz * nz;
  double fn = kn * delta - gamman * vn;
  if (fn < pc.fn_floor) fn = pc.fn_floor;
  // Relative tangential velocity at the contact point.
  const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
  const double vtrx = vtx - (nz * wry - ny * wrz);
  const double vtry = vty - (nx * wrz - nz * wrx);
  const double vtrz = vtz - (ny * wrx - nx * wry);
  // Spring: accumulate, then project into the current tangent plane.
  shear[0] += vtrx * dt;
  shear[1] += vtry * dt;
  shear[2] += vtrz * dt;
  const double rsht = shear[0] * nx + shear[1] * ny + shear[2] * nz;
  shear[0] -= rsht * nx;
  shear[1] -= rsht * ny;
  shear[2] -= rsht * nz;
  const double shr2 = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
  double ftx = -kt * shear[0], fty = -kt * shear[1], ftz = -kt * shear[2];
  const double ft_friction = pc.friction * std::fabs(fn);
  // |F_t,spring| > mu |F_n|, compared squared: the square root only for sliding contacts.
  if (kt * kt * shr2 > ft_friction * ft_friction) {
    // Sliding: force on the Coulomb cone, spring reset to it, no tangential damping.
    const double ratio = ft_friction / (kt * std::sqrt(shr2));
    ftx *= ratio;
    fty *= ratio;
    ftz *= ratio;
    // Spring reset to the cone: -F_t / k_t = ratio * spring.
    shear[0] *= ratio;
    shear[1] *= ratio;
    shear[2] *= ratio;
  } else {
    ftx -= gammat * vtrx;
    fty -= gammat * vtry;
    ftz -= gammat * vtrz;
  }
  ContactForce c;
  c.fx = fn * nx + ftx;
  c.fy = fn * ny + fty;
  c.fz = fn * nz + ftz;
  c.torx = ny * ftz - nz * fty;
  c.tory = nz * ftx - nx * ftz;
  c.torz = nx * fty - ny * ftx;
  c.fn = fn;
  c.kn = kn;
  return c;
}

/// Rolling friction torque r (cdt, rolling_model_cdt.h): r = mu_r k_n delta R_arm w/|w| with its
/// component along n removed; the torque on i is -r (on j +r). Pairs: w = w_i - w_j, R_arm = R*;
/// walls: w = w_i, R_arm = c_i. Writes zero when |w| = 0.
inline void rolling_torque(double mu_r,
                           double kn,
                           double delta,
                           double arm,
                           double nx,
                           double ny,
                           double nz,
                           double wx,
                           double wy,
                           double wz,
                           double out[3]) {
  const double wmag = std::sqrt(wx * wx + wy * wy + wz * wz);
  if (!(wmag > 0.0)) {
    out[0] = out[1] = out[2] = 0.0;
    return;
  }
  const double s = mu_r * kn * delta * arm / wmag;
  double rx = s * wx, ry = s * wy, rz = s * wz;
  const double d = rx * nx + ry * ny + rz * nz;
  rx -= nx * d;
  ry -= ny * d;
  rz -= nz * d;
  out[0] = rx;
  out[1] = ry;
  out[2] = rz;
}

/// Rayleigh time of a sphere (LIGGGHTS fix check/timestep/gran):
/// T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
double rayleigh_time(double radius, double density, const Material& m);

/// Hertz contact duration of an elastic head-on impact at relative speed v:
/// t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
double hertz_contact_time(double meff, double reff, double e_star, double v);

}  // namespace fingering::dem

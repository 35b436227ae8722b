#pragma once
// The Koch-Hill drag law (the paper's ref. [22]) exactly as CFDEMcoupling implements it
// (CFDEMcoupling-PUBLIC src/lagrangian/cfdemParticle/subModels/forceModel/KochHillDrag/
// KochHillDrag.C, KochHillDrag::setForce), for one particle of diameter d in gas of void fraction
// eps, with u_r = u_f - u_p the interstitial slip:
//
//   phi  = clamp(1 - eps, 1e-15, 1 - 1e-15)                     (CFDEM: max(SMALL, min(1-SMALL,
//   .))) Re_p = d eps |u_r| / nu_f                                   (diameter-based, superficial
//   slip) F0   = [1 + 3 sqrt(phi/2) + (135/64) phi ln phi + 16.14 phi]
//          / [1 + 0.681 phi - 8.48 phi^2 + 8.16 phi^3]           for phi < 0.4
//   F0   = 10 phi / eps^3                                       otherwise
//   F3   = 0.0673 + 0.212 phi + 0.0232 / eps^5
//   F    = eps (F0 + F3 Re_p / 2)       (1/2: Koch & Hill define Re with the radius)
//   beta = 18 nu_f rho_f eps F / d^2                            (kg m^-3 s^-1)
//   K    = V_p beta   (model A; model B divides by eps)         (kg/s)
//   f_d  = K u_r
//
// One deliberate difference: CFDEM sets K = 0 when |u_r| = 0 exactly (the force is zero either
// way); here K is then the Re_p = 0 limit, because the gas treats K implicitly and a zero there
// would switch the drag off for a particle that happens to move with the gas.
namespace fingering::coupling {

enum class DragModel {
  kA,  ///< CFDEM "model A" (set I): the gas feels -eps grad p, particles -V_p grad p + K u_r
  kB,  ///< CFDEM "model B" (set II): K divided by eps
};

struct KochHill {
  double solid_fraction = 0.0;  ///< phi after the clamp
  double reynolds = 0.0;        ///< Re_p
  double F0 = 0.0, F3 = 0.0, F = 0.0;
  double beta = 0.0;         ///< kg/(m^3 s)
  double coefficient = 0.0;  ///< K, kg/s: the drag force is K u_r
};

/// Koch-Hill drag of one particle. Needs d > 0, 0 < eps <= 1, slip >= 0, rho_f > 0, mu_f > 0
/// (checked with FINGERING_ASSERT: the callers validate the inputs).
KochHill koch_hill(double diameter_m,
                   double void_fraction,
                   double slip_speed_m_per_s,
                   double fluid_density_kg_per_m3,
                   double fluid_viscosity_pa_s,
                   DragModel model = DragModel::kA);

/// Dynamic pressure gradient -dp/dz (Pa/m, excluding hydrostatics) across a fixed bed of particles
/// at rest through which gas flows with superficial velocity U, in model A: the gas momentum
/// balance 0 = -eps grad p - n K U/eps gives -grad p = phi beta U / eps^2.
double fixed_bed_pressure_gradient(double diameter_m,
                                   double void_fraction,
                                   double superficial_velocity_m_per_s,
                                   double fluid_density_kg_per_m3,
                                   double fluid_viscosity_pa_s);

/// Ergun's fixed-bed pressure gradient, Pa/m:
/// 150 mu U phi^2 / (eps^3 d^2) + 1.75 rho U^2 phi / (eps^3 d).
double ergun_pressure_gradient(double diameter_m,
                               double void_fraction,
                               double superficial_velocity_m_per_s,
                               double fluid_density_kg_per_m3,
                               double fluid_viscosity_pa_s);

/// Minimum fluidisation velocity of a bed of one species by the Koch-Hill law: the U at which the
/// fixed-bed pressure gradient carries the bed's buoyant weight, phi beta U / eps^2 =
/// phi (rho_p - rho_f) g, found by bracketing and bisection to 1e-12 relative (the left side
/// grows monotonically with U).
double minimum_fluidisation_velocity(double diameter_m,
                                     double particle_density_kg_per_m3,
                                     double void_fraction,
                                     double fluid_density_kg_per_m3,
                                     double fluid_viscosity_pa_s,
                                     double gravity_m_per_s2 = 9.81);

/// Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7, Ar = d^3 rho_f (rho_p - rho_f) g /
/// mu^2, U_mf = Re_mf mu / (rho_f d).
double wen_yu_minimum_fluidisation_velocity(double diameter_m,
                                            double particle_density_kg_per_m3,
                                            double fluid_density_kg_per_m3,
                                            double fluid_viscosity_pa_s,
                                            double gravity_m_per_s2 = 9.81);

}  // namespace fingering::coupling

#pragma once
// The result of a fluidisation sweep (lib/simulate fluidisation.hpp makes it, lib/results writes
// it): a value type, so that the results files need no generator to describe it.
#include <cstddef>
#include <vector>

namespace fingering::coupling {

struct FluidisationPoint {
  double u_m_per_s = 0;
  bool fixed_bed = true;  ///< classified by the Koch-Hill U_mf at 0.4 (above)
  double pressure_drop_pa =
      0;                      ///< inlet (Eq. G10 of docs/gas.md) - outlet - gas column, window mean
  double distributor_pa = 0;  ///< force of the bed on the bottom / area, window mean
  double momentum_rate_pa = 0;  ///< change of the bed's z momentum over the window / area
};

struct FluidisationCurve {
  std::size_t particles = 0;
  double diameter_m = 0, density_kg_per_m3 = 0;
  double weight_per_area_pa = 0;      ///< buoyant weight of the bed / cross-section
  double bed_void_fraction_top = 0;   ///< 1 - solid volume / (area x bed top)
  double bed_void_fraction_grid = 0;  ///< mean gas-grid void fraction inside the bed
  std::vector<FluidisationPoint> points;
  /// U_mf where the fixed-bed branch (least squares dp = a U + b U^2 on the fixed points)
  /// reaches the weight; NaN with fewer than two fixed points.
  double u_mf_sweep_m_per_s = 0;
  double u_mf_koch_hill_m_per_s = 0;     ///< at bed_void_fraction_grid
  double u_mf_koch_hill_04_m_per_s = 0;  ///< at void fraction 0.4
  double u_mf_wen_yu_m_per_s = 0;
};

}  // namespace fingering::coupling

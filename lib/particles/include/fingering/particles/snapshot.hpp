#pragma once
// One particle snapshot in SI units: what every reader produces (LIGGGHTS text dumps, the
// toolkit's HDF5 snapshots) and what the generator (a later module) writes. Structure of arrays,
// one entry per particle, all arrays the same length. Optional per-particle columns are empty
// when the source lacks them; an analysis that needs one checks has_*() and names it if absent.
//
// Contacts (pair forces) come separately, from `dump local` of compute pair/gran/local or from the
// generator, and are matched to particles by id.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace fingering::particles {

/// Axis-aligned simulation box [lo, hi] in m.
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d size() const { return hi - lo; }
};

struct Snapshot {
  std::int64_t step = 0;   ///< DEM step number (TIMESTEP)
  double time_s = 0.0;     ///< physical time, s (from a time column, or step * dt)
  Box box;
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<Eigen::Vector3d> position_m;
  std::vector<Eigen::Vector3d> velocity_m_per_s;   ///< empty if absent
  std::vector<double> radius_m;
  std::vector<double> mass_kg;                     ///< from mass, or density * 4/3 pi r^3
  std::vector<double> density_kg_per_m3;           ///< empty if absent (derivable from mass)
  std::vector<Eigen::Vector3d> force_n;            ///< total force on the particle; empty if absent
  std::vector<Eigen::Vector3d> omega_rad_per_s;    ///< empty if absent
  std::string source;  ///< "file:line" of the snapshot header, for messages

  std::size_t size() const { return id.size(); }
  bool has_velocity() const { return velocity_m_per_s.size() == id.size() && !id.empty(); }
  bool has_force() const { return force_n.size() == id.size() && !id.empty(); }
  bool has_omega() const { return omega_rad_per_s.size() == id.size() && !id.empty(); }
};

/// Pair contacts of one step. Particle-particle rows name both ids; wall contacts have
/// id_j = kWallId and contact_point_m set (the branch vector then runs to the contact point).
struct Contacts {
  static constexpr std::int64_t kWallId = -1;
  std::int64_t step = 0;
  std::vector<std::int64_t> id_i;
  std::vector<std::int64_t> id_j;
  std::vector<Eigen::Vector3d> force_on_i_n;      ///< force exerted on i by j (or by the wall)
  std::vector<Eigen::Vector3d> contact_point_m;   ///< wall contacts only; empty otherwise
  std::string source;
  std::size_t size() const { return id_i.size(); }
};

}  // namespace fingering::particles

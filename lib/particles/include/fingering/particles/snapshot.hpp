#pragma once
// One particle snapshot in SI units: what every reader produces (LIGGGHTS text dumps, the
// toolkit's HDF5 snapshots) and what the generator (a later module) writes. Structure of arrays,
// one entry per particle, all arrays the same length. Optional per-particle columns are empty
// when the source lacks them; an analysis that needs one checks has_*() and names it if absent.
//
// Contacts (pair forces) come separately, from `dump local` of compute pair/gran/local or from the
// generator, and are matched to particles by id.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fingering::particles {

/// Axis-aligned simulation box [lo, hi] in m.
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  /// Periodic along x, y, z ('pp' in a LAMMPS/LIGGGHTS BOX BOUNDS line). Positions of periodic
  /// axes are wrapped into [lo, hi); branch vectors across the boundary need the minimum image.
  std::array<bool, 3> periodic = {false, false, false};
  Eigen::Vector3d size() const { return hi - lo; }
};

struct Snapshot {
  std::int64_t step = 0;  ///< DEM step number (TIMESTEP)
  double time_s = 0.0;    ///< physical time, s (from a time column, or step * dt)
  Box box;
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<Eigen::Vector3d> position_m;
  std::vector<Eigen::Vector3d> velocity_m_per_s;  ///< empty if absent
  std::vector<double> radius_m;
  std::vector<double> mass_kg;                   ///< from mass, or density * 4/3 pi r^3
  std::vector<double> density_kg_per_m3;         ///< empty if absent (derivable from mass)
  std::vector<Eigen::Vector3d> force_n;          ///< total force on the particle; empty if absent
  std::vector<Eigen::Vector3d> omega_rad_per_s;  ///< empty if absent
  std::string source;  ///< "file:line" of the snapshot header, for messages
  /// False when the source gave neither a time nor a time step (time_s is then 0, not a time).
  bool time_known = false;
  /// Column names as the source listed them (e.g. "id type x y z vx vy vz radius mass"), so that
  /// a missing column can be named; the HDF5 reader lists the canonical names of what it found.
  std::vector<std::string> columns;

  std::size_t size() const { return id.size(); }
  bool has_type() const { return type.size() == id.size() && !id.empty(); }
  bool has_radius() const { return radius_m.size() == id.size() && !id.empty(); }
  bool has_mass() const { return mass_kg.size() == id.size() && !id.empty(); }
  bool has_density() const { return density_kg_per_m3.size() == id.size() && !id.empty(); }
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
  std::vector<Eigen::Vector3d> force_on_i_n;     ///< force exerted on i by j (or by the wall)
  std::vector<Eigen::Vector3d> contact_point_m;  ///< wall contacts only; empty otherwise
  std::string source;
  // Optional extras (empty when the source lacks them).
  Box box;                                    ///< from the dump header, if any
  std::vector<Eigen::Vector3d> position_i_m;  ///< centre of i as the dump printed it
  std::vector<Eigen::Vector3d> position_j_m;  ///< centre of j (pair rows only)
  std::vector<std::uint8_t> periodic;         ///< 1: pair interacts across a periodic boundary
  std::vector<int> wall_mesh_id;              ///< wall rows: index of the mesh in fix wall/gran
  /// For messages about single rows: the file, and the line of row 0 (rows are consecutive
  /// lines); first_row_line is 0 when rows have no lines (HDF5).
  std::string path;
  std::int64_t first_row_line = 0;

  std::size_t size() const { return id_i.size(); }
  bool has_contact_points() const { return contact_point_m.size() == id_i.size() && !id_i.empty(); }
  bool has_positions() const { return position_i_m.size() == id_i.size() && !id_i.empty(); }
};

/// The gas of a coupled run on its grid at the time of a snapshot: cell-centred values, cell
/// (i, j, k) at flat index i + nx (j + ny k) (x fastest), the grid's corner at origin_m (lab
/// frame: the grid moves with the vibrating container). An optional group of a snapshot, so
/// files of DEM-only runs and older readers are unaffected (format version stays 1).
struct GasFields {
  std::array<int, 3> cells{0, 0, 0};
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d spacing_m = Eigen::Vector3d::Zero();
  std::vector<double> void_fraction;
  std::vector<double> pressure_pa;
  std::vector<Eigen::Vector3d> velocity_m_per_s;  ///< interstitial
  std::size_t size() const { return void_fraction.size(); }
  bool empty() const { return void_fraction.empty(); }
};

}  // namespace fingering::particles

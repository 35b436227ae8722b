#pragma once
// The particles.h5 layout, spelled once (hdf5_snapshots.hpp and docs/formats-particles.md
// describe it): the names the writer (hdf5_writer.cpp), the reader (hdf5_reader.cpp) and the
// XDMF sidecar (snapshot_sink.cpp) share. A name changed here changes the format: bump
// kHdf5FormatVersion and keep reading the old one.
#include <cstddef>
#include <cstdio>
#include <string>

namespace fingering::particles::detail {

inline constexpr const char* kFormat = "fingering-particles";  ///< the root attribute "format"

namespace layout {

// Root: attributes, and the group of snapshots.
inline constexpr const char* kFormatAttr = "format";
inline constexpr const char* kFormatVersionAttr = "format_version";
inline constexpr const char* kCreatorAttr = "creator";
inline constexpr const char* kSnapshotCountAttr = "snapshot_count";
inline constexpr const char* kSnapshots = "snapshots";

// Every dataset's unit.
inline constexpr const char* kUnitsAttr = "units";

// A snapshot group's attributes.
inline constexpr const char* kStepAttr = "step";
inline constexpr const char* kTimeAttr = "time_s";
inline constexpr const char* kTimeKnownAttr = "time_known";
inline constexpr const char* kBoxLoAttr = "box_lo_m";
inline constexpr const char* kBoxHiAttr = "box_hi_m";
inline constexpr const char* kBoxPeriodicAttr = "box_periodic";
inline constexpr const char* kOriginAttr = "origin";

// A snapshot's per-particle datasets (id and position required).
inline constexpr const char* kId = "id";
inline constexpr const char* kType = "type";
inline constexpr const char* kPosition = "position";
inline constexpr const char* kVelocity = "velocity";
inline constexpr const char* kRadius = "radius";
inline constexpr const char* kMass = "mass";
inline constexpr const char* kDensity = "density";
inline constexpr const char* kForce = "force";
inline constexpr const char* kOmega = "omega";

// The contacts/ group of a snapshot (step and origin attributes as the snapshot's).
inline constexpr const char* kContacts = "contacts";
inline constexpr const char* kIdI = "id_i";
inline constexpr const char* kIdJ = "id_j";
inline constexpr const char* kContactForce = "force";
inline constexpr const char* kContactPoint = "contact_point";
inline constexpr const char* kPositionI = "position_i";
inline constexpr const char* kPositionJ = "position_j";
inline constexpr const char* kPeriodic = "periodic";
inline constexpr const char* kWallMeshId = "wall_mesh_id";

// The gas/ group of a snapshot (coupled runs).
inline constexpr const char* kGas = "gas";
inline constexpr const char* kCellsAttr = "cells";
inline constexpr const char* kGridOriginAttr = "origin_m";
inline constexpr const char* kSpacingAttr = "spacing_m";
inline constexpr const char* kVoidFraction = "void_fraction";
inline constexpr const char* kPressure = "pressure";
inline constexpr const char* kGasVelocity = "velocity";

/// Name of snapshot k in /snapshots: six digits, so the names sort in file order.
inline std::string snapshot_name(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", k);
  return name;
}

/// "/snapshots/NNNNNN/": the path of snapshot k's group, as the XDMF sidecar points into it.
inline std::string snapshot_path(std::size_t k) {
  return std::string("/") + kSnapshots + "/" + snapshot_name(k) + "/";
}

}  // namespace layout
}  // namespace fingering::particles::detail

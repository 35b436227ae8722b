#pragma once
// The toolkit's own particle file: HDF5, one file per run (many snapshots) or per snapshot.
// Layout (format "fingering-particles", version 1; full description in docs/formats-particles.md):
//
//   /                      attrs format, format_version, creator, snapshot_count
//   /snapshots/000000      attrs step, time_s, time_known, box_lo_m[3], box_hi_m[3],
//                                box_periodic[3], origin (where the snapshot came from)
//     id (N, int64)  type (N, int32)  position (N x 3, m)  velocity (N x 3, m/s)
//     radius (N, m)  mass (N, kg)  density (N, kg/m^3)  force (N x 3, N)  omega (N x 3, rad/s)
//     contacts/            attrs step
//       id_i, id_j (M, int64; id_j = -1 for walls)  force (M x 3, N, on i by j)
//       contact_point (M x 3, m)  position_i, position_j (M x 3, m)  periodic (M, uint8)
//       wall_mesh_id (M, int32)
//     gas/                 (coupled runs only) attrs cells[3] (nx, ny, nz), origin_m[3],
//                                spacing_m[3]
//       void_fraction (nz x ny x nx, 1)  pressure (nz x ny x nx, Pa)
//       velocity (nz x ny x nx x 3, m/s, interstitial)
//
// Every dataset carries a "units" attribute. Only id and position are required; the optional
// per-particle datasets are written when the Snapshot has them. The writer goes through
// AtomicOutput: nothing appears at the target until commit().
//
// **Example**:
//   Hdf5SnapshotWriter out("run.h5");
//   out.write(snapshot, &contacts);
//   out.commit();
//   Hdf5SnapshotReader in("run.h5");
//   Snapshot s; Contacts c;
//   while (in.next(s, &c)) { ... }
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fingering/particles/snapshot.hpp"

namespace fingering::particles {

inline constexpr int kHdf5FormatVersion = 1;

// GasFields (the `gas/` group of a snapshot) is declared in snapshot.hpp.

struct Hdf5WriteOptions {
  /// gzip level 0..9 for the datasets (0: uncompressed); shuffle is on with compression.
  int compression_level = 4;
  /// Free text stored in the root attribute "creator" (the toolkit version is added).
  std::string creator = "fingering";
  /// true: the file is built in memory and written in one go at commit (a full disk cannot
  /// hurt HDF5). false: HDF5 writes straight into the temporary file, for files larger than
  /// memory; check the free space first (core::require_free_space; lib/h5 says why).
  bool in_memory = true;
};

class Hdf5SnapshotWriter {
 public:
  /// Starts a temporary file beside `path` (InputError if that is impossible).
  explicit Hdf5SnapshotWriter(const std::filesystem::path& path, Hdf5WriteOptions options = {});
  /// Without commit() the temporary file is removed.
  ~Hdf5SnapshotWriter();
  Hdf5SnapshotWriter(const Hdf5SnapshotWriter&) = delete;
  Hdf5SnapshotWriter& operator=(const Hdf5SnapshotWriter&) = delete;

  /// Appends one snapshot (and its contacts and gas fields, if given). Both are validated first
  /// (validate_snapshot / validate_contacts: InputError naming the snapshot's source; gas
  /// arrays must match cells).
  void write(const Snapshot& snapshot,
             const Contacts* contacts = nullptr,
             const GasFields* gas = nullptr);
  /// Closes the file and renames it onto the target.
  void commit();
  std::size_t count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes all snapshots (contacts[k] belongs to snapshots[k] when given) and commits.
void write_hdf5_snapshots(const std::filesystem::path& path,
                          const std::vector<Snapshot>& snapshots,
                          const std::vector<Contacts>* contacts = nullptr,
                          const Hdf5WriteOptions& options = {});

class Hdf5SnapshotReader {
 public:
  /// InputError if the file is not HDF5, not of format "fingering-particles", or newer.
  explicit Hdf5SnapshotReader(const std::filesystem::path& path);
  ~Hdf5SnapshotReader();
  Hdf5SnapshotReader(Hdf5SnapshotReader&&) noexcept;
  Hdf5SnapshotReader& operator=(Hdf5SnapshotReader&&) noexcept;

  std::size_t size() const;
  /// Snapshot `index` (0-based, in file order); Snapshot::source is "<file>:/snapshots/NNNNNN".
  Snapshot read(std::size_t index) const;
  bool has_contacts(std::size_t index) const;
  /// Contacts of snapshot `index`; false (and `out` emptied) if it has none.
  bool read_contacts(std::size_t index, Contacts& out) const;
  bool has_gas(std::size_t index) const;
  /// Gas fields of snapshot `index`; false (and `out` emptied) if it has none.
  bool read_gas(std::size_t index, GasFields& out) const;
  /// Streaming: the next snapshot (and its contacts into *contacts, gas into *gas, emptied if
  /// none).
  bool next(Snapshot& out, Contacts* contacts = nullptr, GasFields* gas = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fingering::particles

#pragma once
// The one way analyses receive particle data: a SnapshotSource hands out Frames — a snapshot and
// every contact set of the same step — one at a time, whatever the files are (LIGGGHTS text
// `dump custom` with its `dump local` contact files, or the toolkit's HDF5 snapshot files with
// their contact groups). The generator feeds the same interface from memory.
//
// A source checks each frame once (the readers' own invariants, validate_contacts, and every
// contact row's particles found by id), so the analyses downstream take checked input.
//
// **Example**:
//   SnapshotSourceOptions o;
//   o.timestep_s = 1e-5;
//   o.contact_files = {"pair.local"};
//   auto source = open_snapshots({"dump.txt"}, o);
//   Frame f;
//   while (source->next(f)) analyse(f.snapshot, f.contacts);
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fingering/particles/checks.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/snapshot.hpp"

namespace fingering::particles {

/// One step: the snapshot and its contact sets (pair rows and wall rows may come as separate
/// sets, as LIGGGHTS dumps them to separate files). matches[k] finds the particles of
/// contacts[k]'s rows in the snapshot. gas: the gas of a coupled run at this step (the HDF5
/// snapshot's `gas/` group), empty when the file has none (text dumps, DEM-only runs).
struct Frame {
  Snapshot snapshot;
  std::vector<Contacts> contacts;
  std::vector<ContactMatch> matches;
  GasFields gas;
};

/// Checks a frame built in code: validate_snapshot() (skipped when `snapshot_checked`: every
/// reader guarantees those invariants already), then validate_contacts() and match_contacts()
/// for each contact set (same step required). Fills matches.
void check_frame(Frame& frame, bool snapshot_checked = false);

class SnapshotSource {
 public:
  virtual ~SnapshotSource() = default;
  /// The next frame, checked (see check_frame); false at the end.
  virtual bool next(Frame& frame) = 0;
  /// Every file read so far or to be read (snapshot files first, then contact files), in order.
  virtual std::vector<std::string> inputs() const = 0;
  /// Contact steps that no snapshot had (known once next() returned false): LIGGGHTS dumps
  /// contacts and particles with separate `dump` commands whose intervals can disagree.
  virtual std::vector<std::int64_t> unmatched_contact_steps() const { return {}; }
};

struct SnapshotSourceOptions {
  /// Format of the snapshot files; nullopt = detect_format() per file.
  std::optional<ParticleFormat> format;
  /// DEM time step for text dumps without a time (time = step * dt), s; 0 = unknown.
  double timestep_s = 0.0;
  /// Units of the text dumps (snapshots and contacts); HDF5 snapshot files are SI, and a
  /// non-identity scale given with one is an InputError.
  UnitScale units;
  /// `dump local` files of compute pair/gran/local and compute wall/gran/local, with the
  /// keywords the compute was given (empty: its defaults). Text snapshots only: HDF5 snapshot
  /// files carry their own contacts.
  std::vector<std::filesystem::path> contact_files, wall_contact_files;
  std::string contact_layout, wall_contact_layout;
  /// How messages name the contact settings (the CLI passes its flags, e.g. "--contacts").
  struct Names {
    std::string contacts = "contact_files", wall_contacts = "wall_contact_files";
    std::string units = "units";
  } names{};
};

/// Opens snapshot files of any format. Contact files are read up front and indexed by step
/// (they are small next to the snapshots); snapshots stream one at a time. Throws InputError for
/// a file of the wrong kind (a dump local given as a snapshot file), a second contact block for
/// one step, or contact files given with HDF5 snapshots.
std::unique_ptr<SnapshotSource> open_snapshots(const std::vector<std::filesystem::path>& paths,
                                               const SnapshotSourceOptions& options = {});

}  // namespace fingering::particles

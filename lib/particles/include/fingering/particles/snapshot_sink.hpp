#pragma once
// Where a run's snapshots go: the writing side of SnapshotSource. A sink takes the
// frames of a run as they come, makes what it has so far durable at each checkpoint (so that a
// killed run loses nothing before its last checkpoint), and assembles the output at the end.
//
// Hdf5RunSink is the run folder's (simulate/run.hpp), beside the reader and writer of the
// same layout (hdf5_snapshots.hpp): while running, snapshots go to
// DIR/.parts/part_NNNNNN.h5 (one per checkpoint interval, committed with each checkpoint);
// finish() merges them into DIR/particles.h5 (layout: particles/hdf5_snapshots.hpp) and writes
// the XDMF sidecar DIR/particles.xdmf that lets ParaView/VisIt read it (the one place the
// sidecar names particles.h5's datasets).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/particles/snapshot.hpp"

namespace fingering::particles {

class SnapshotSink {
 public:
  virtual ~SnapshotSink() = default;
  /// One frame (gas: nullptr or empty for none).
  virtual void write(const Snapshot& s, const Contacts& contacts, const GasFields* gas) = 0;
  /// Makes every frame written so far durable.
  virtual void commit() = 0;
};

class Hdf5RunSink : public SnapshotSink {
 public:
  /// `committed`: parts already committed (a resumed run's checkpoint count).
  Hdf5RunSink(std::filesystem::path dir, Hdf5WriteOptions options, std::int64_t committed);
  ~Hdf5RunSink() override;

  void write(const Snapshot& s, const Contacts& contacts, const GasFields* gas) override;
  void commit() override;
  std::int64_t committed() const { return committed_; }

  /// A resumed run: removes parts written after the checkpoint (their steps will be run again);
  /// InputError "<what>: snapshot part ... is missing" when a committed one is gone.
  void drop_uncommitted(const std::string& what);

  /// Merges the committed parts into particles.h5 and writes particles.xdmf; returns the number
  /// of snapshots. The parts stay until remove_parts(), so that a merge that fails or is killed
  /// can be done again from them (`retry`: how the message says to try again).
  std::size_t finish(const std::string& retry);
  /// Removes DIR/.parts (once the run folder is marked complete: run.hpp).
  void remove_parts();

  static std::string part_name(std::int64_t k);

 private:
  std::filesystem::path dir_, parts_;
  Hdf5WriteOptions options_;
  std::int64_t committed_ = 0;
  std::unique_ptr<Hdf5SnapshotWriter> open_;
};

}  // namespace fingering::particles

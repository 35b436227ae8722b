#pragma once
// The run folder's hooks on the driver (driver.hpp), in the order a run adds them after the
// gas: the log (log.csv rows), the snapshots (a SnapshotSink), the checkpoints
// (checkpoint.bin, committing the sink and writing log.csv), then a progress bar and a stop
// after N steps (tests). All share the run's CheckpointInfo, the bookkeeping a checkpoint
// stores.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>

#include "fingering/core/progress.hpp"
#include "fingering/particles/snapshot_sink.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/driver.hpp"

namespace fingering::simulate {

/// Stops a run that blew up with one line naming the keys that likely caused it (`suspects`):
/// every `every` steps, before the other hooks (the gas, the log, the snapshots) read the state,
/// every position and velocity must be finite. Without it the snapshot writer stopped the run
/// with "position of entry 0 is NaN or inf", naming no key (issue 23 #3).
class BlowUpHook : public Hook {
 public:
  BlowUpHook(std::int64_t every, std::string suspects)
      : every_(every), suspects_(std::move(suspects)) {}
  void start(dem::Engine& e) override { check(e); }
  void before_step(dem::Engine& e) override {
    if (e.step_count() % every_ == 0) check(e);
  }

 private:
  void check(const dem::Engine& e) const;
  std::int64_t every_;
  std::string suspects_;
};

/// A row of log.csv every `every` steps and at step `last` (and one at the start).
class LogHook : public Hook {
 public:
  LogHook(CheckpointInfo& info, std::int64_t every, std::int64_t last, const dem::Engine& e);
  void start(dem::Engine& e) override;
  bool records(std::int64_t next) const override { return next % every_ == 0 || next == last_; }
  bool after_step(dem::Engine& e) override;
  /// log.csv: the header and every row so far.
  void write(const std::filesystem::path& path) const;

 private:
  double rate_now(const dem::Engine& e);
  CheckpointInfo& info_;
  std::int64_t every_, last_;
  std::chrono::steady_clock::time_point clock_;
  std::int64_t clock_step_;
};

/// A snapshot (particles, contacts, gas fields) every `every` steps and at step `last`.
class SnapshotHook : public Hook {
 public:
  using GasFieldsOf = std::function<particles::GasFields(const dem::Engine&)>;
  /// `gas`: the gas fields to write beside the particles (empty function: none).
  SnapshotHook(CheckpointInfo& info,
               particles::SnapshotSink& sink,
               std::int64_t every,
               std::int64_t last,
               GasFieldsOf gas);
  void start(dem::Engine& e) override { write(e); }
  bool records(std::int64_t next) const override { return next % every_ == 0 || next == last_; }
  bool after_step(dem::Engine& e) override;

 private:
  void write(const dem::Engine& e);
  CheckpointInfo& info_;
  particles::SnapshotSink& sink_;
  std::int64_t every_, last_;
  GasFieldsOf gas_;
};

/// A checkpoint every `every` steps before `last` (and one at the start): the sink committed,
/// the engine and `extra` (the gas coupling, or null) saved, log.csv written.
class CheckpointHook : public Hook {
 public:
  CheckpointHook(CheckpointInfo& info,
                 particles::Hdf5RunSink& sink,
                 const LogHook& log,
                 const Restartable* extra,
                 std::filesystem::path dir,
                 std::int64_t every,
                 std::int64_t last);
  void start(dem::Engine& e) override { save(e); }
  bool after_step(dem::Engine& e) override;
  void save(const dem::Engine& e);

 private:
  CheckpointInfo& info_;
  particles::Hdf5RunSink& sink_;
  const LogHook& log_;
  const Restartable* extra_;
  std::filesystem::path dir_;
  std::int64_t every_, last_;
};

/// Advances a progress bar by one per step.
class ProgressHook : public Hook {
 public:
  explicit ProgressHook(Progress& p) : progress_(p) {}
  bool after_step(dem::Engine&) override {
    progress_.advance();
    return false;
  }

 private:
  Progress& progress_;
};

/// Stops the run after `steps` steps (as if killed; tests). 0: never.
class StopAfterHook : public Hook {
 public:
  explicit StopAfterHook(std::int64_t steps) : steps_(steps) {}
  bool after_step(dem::Engine&) override { return steps_ > 0 && ++done_ >= steps_; }

 private:
  std::int64_t steps_, done_ = 0;
};

}  // namespace fingering::simulate

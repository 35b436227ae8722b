#pragma once
// The one time loop of the generator, as LAMMPS' Verlet::run with its fixes and output: the
// driver steps the engine, and everything else a run does between steps is a Hook — the gas
// coupling (gas_coupling.hpp), the snapshot output, the log, the checkpoints (run_hooks.hpp), a
// progress bar, a fluidisation hold's sampling (fluidisation.cpp). Each step:
//   1. before_step of every hook, in the order they were added (the gas exchanges here),
//   2. the engine's step, recording contact forces and diagnostics if any hook asks (records),
//   3. after_step of every hook, in order (output here); a hook may stop the run.
// start() is the same for the state before the first step of a run that begins here (not of a
// resumed one). The loop knows no hook by name.
#include <cstdint>
#include <vector>

#include "fingering/dem/engine.hpp"

namespace fingering::simulate {

class Hook {
 public:
  virtual ~Hook() = default;
  /// Once, before the first step of a run that begins at the engine's state.
  virtual void start(dem::Engine& e) { (void)e; }
  /// Before each step; the engine stands at the step before.
  virtual void before_step(dem::Engine& e) { (void)e; }
  /// Whether step `next` (the coming one) must record contact forces and diagnostics.
  virtual bool records(std::int64_t next) const {
    (void)next;
    return false;
  }
  /// After each step. True stops the run there.
  virtual bool after_step(dem::Engine& e) {
    (void)e;
    return false;
  }
};

class Driver {
 public:
  /// Adds a hook (not owned; it must outlive the driver's runs). Order is the call order.
  void add(Hook& h) { hooks_.push_back(&h); }
  /// Every hook's start(), in order.
  void start(dem::Engine& e);
  /// Steps `e` until its step count is `end`; false when a hook stopped it before.
  bool run(dem::Engine& e, std::int64_t end);

 private:
  std::vector<Hook*> hooks_;
};

}  // namespace fingering::simulate

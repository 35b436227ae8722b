#include "run_hooks.hpp"

#include <cmath>
#include <cstdio>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"

namespace fingering::simulate {
namespace {

const char* kLogHeader =
    "time_s,kinetic_energy_j,contacts,wall_contacts,max_overlap_m,bottom_fz_n,lid_fz_n,"
    "x_lo_fx_n,x_hi_fx_n,y_lo_fy_n,y_hi_fy_n,particle_steps_per_s\n";

std::string log_row(const dem::Engine& e, double rate) {
  const dem::Diagnostics d = e.diagnostics();
  char buf[512];
  std::snprintf(buf,
                sizeof buf,
                "%.9g,%.9g,%zu,%zu,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.4g\n",
                e.time(),
                d.kinetic_energy,
                d.contacts,
                d.wall_contacts,
                d.max_overlap,
                d.wall_force[4][2],
                d.wall_force[5][2],
                d.wall_force[0][0],
                d.wall_force[1][0],
                d.wall_force[2][1],
                d.wall_force[3][1],
                rate);
  return buf;
}

}  // namespace

void BlowUpHook::check(const dem::Engine& e) const {
  const dem::ParticleState& s = e.state();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double sum = s.x[i] + s.y[i] + s.z[i] + s.vx[i] + s.vy[i] + s.vz[i];
    if (std::isfinite(sum)) continue;  // NaN or inf in any of them makes the sum so
    char buf[160];
    std::snprintf(buf,
                  sizeof buf,
                  "the run blew up at t = %.6g s (step %lld): particle %lld's position or "
                  "velocity is NaN or inf; ",
                  e.time(),
                  static_cast<long long>(e.step_count()),
                  static_cast<long long>(s.id[i]));
    throw InputError(buf + suspects_);
  }
}

LogHook::LogHook(CheckpointInfo& info, std::int64_t every, std::int64_t last, const dem::Engine& e)
    : info_(info),
      every_(every),
      last_(last),
      clock_(std::chrono::steady_clock::now()),
      clock_step_(e.step_count()) {}

void LogHook::start(dem::Engine& e) { info_.log_rows += log_row(e, 0.0); }

double LogHook::rate_now(const dem::Engine& e) {
  const auto now = std::chrono::steady_clock::now();
  const double sec = std::chrono::duration<double>(now - clock_).count();
  const double n = static_cast<double>(e.state().size());
  const double r = sec > 0 ? static_cast<double>(e.step_count() - clock_step_) * n / sec : 0.0;
  clock_ = now;
  clock_step_ = e.step_count();
  return r;
}

bool LogHook::after_step(dem::Engine& e) {
  if (records(e.step_count())) info_.log_rows += log_row(e, rate_now(e));
  return false;
}

void LogHook::write(const std::filesystem::path& path) const {
  write_text_atomically(path, std::string(kLogHeader) + info_.log_rows);
}

SnapshotHook::SnapshotHook(CheckpointInfo& info,
                           particles::SnapshotSink& sink,
                           std::int64_t every,
                           std::int64_t last,
                           GasFieldsOf gas)
    : info_(info), sink_(sink), every_(every), last_(last), gas_(std::move(gas)) {}

void SnapshotHook::write(const dem::Engine& e) {
  const particles::GasFields g = gas_ ? gas_(e) : particles::GasFields{};
  sink_.write(e.snapshot(), e.contacts(), &g);
  ++info_.snapshots_written;
}

bool SnapshotHook::after_step(dem::Engine& e) {
  if (records(e.step_count())) write(e);
  return false;
}

CheckpointHook::CheckpointHook(CheckpointInfo& info,
                               particles::Hdf5RunSink& sink,
                               const LogHook& log,
                               const Restartable* extra,
                               std::filesystem::path dir,
                               std::int64_t every,
                               std::int64_t last)
    : info_(info),
      sink_(sink),
      log_(log),
      extra_(extra),
      dir_(std::move(dir)),
      every_(every),
      last_(last) {}

void CheckpointHook::save(const dem::Engine& e) {
  sink_.commit();
  info_.part_count = sink_.committed();
  save_checkpoint(dir_ / "checkpoint.bin", e, info_, extra_);
  log_.write(dir_ / "log.csv");
}

bool CheckpointHook::after_step(dem::Engine& e) {
  const std::int64_t k = e.step_count();
  if (k % every_ == 0 && k < last_) save(e);
  return false;
}

}  // namespace fingering::simulate

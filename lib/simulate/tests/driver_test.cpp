// The driver's loop (driver.hpp): hooks called in the order added, before and after each step,
// the step recording when any hook asks, start() only on request, and a hook stopping the run.
// Checked on a two-particle engine against the plain loop of Engine::step.
#include "fingering/simulate/driver.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fingering::simulate {
namespace {

dem::Engine two_particles() {
  dem::EngineParams p;
  p.container.width = p.container.depth = p.container.height = 0.1;
  p.species = {dem::SpeciesInfo{1, 2500.0, dem::Material{5e6, 0.2}}};
  p.wall_material = dem::Material{5e6, 0.2};
  p.dt = 1e-5;
  dem::ParticleState s;
  s.push(1, 0, 0.02, 0.05, 0.05, 1e-3, 1e-5);
  s.push(2, 0, 0.05, 0.05, 0.00099, 1e-3, 1e-5);  // pressed 10 um into the floor
  dem::Engine e(p, s);
  e.prime();
  return e;
}

// Writes what it sees into a shared trace: "<name>:<phase>@<step>".
class Tracer : public Hook {
 public:
  Tracer(std::string name,
         std::vector<std::string>& trace,
         std::int64_t record_every,
         std::int64_t stop_at = -1)
      : name_(std::move(name)), trace_(trace), every_(record_every), stop_at_(stop_at) {}
  void start(dem::Engine& e) override { note("start", e); }
  void before_step(dem::Engine& e) override { note("before", e); }
  bool records(std::int64_t next) const override { return every_ > 0 && next % every_ == 0; }
  bool after_step(dem::Engine& e) override {
    note("after", e);
    return e.step_count() == stop_at_;
  }

 private:
  void note(const char* what, const dem::Engine& e) {
    trace_.push_back(name_ + ":" + what + "@" + std::to_string(e.step_count()));
  }
  std::string name_;
  std::vector<std::string>& trace_;
  std::int64_t every_, stop_at_;
};

// Whether each step recorded: only a record step renews the diagnostics' wall forces, and the
// floor's force on the bouncing particle changes every step.
class RecordSpy : public Hook {
 public:
  void before_step(dem::Engine& e) override { before_ = e.diagnostics().wall_force[4][2]; }
  bool after_step(dem::Engine& e) override {
    recorded.push_back(e.diagnostics().wall_force[4][2] != before_);
    return false;
  }
  std::vector<bool> recorded;

 private:
  double before_ = 0.0;
};

TEST(Driver, HooksRunInOrderAroundEachStep) {
  dem::Engine e = two_particles();
  std::vector<std::string> trace;
  Tracer a("a", trace, 0), b("b", trace, 0);
  Driver d;
  d.add(a);
  d.add(b);
  d.start(e);
  EXPECT_TRUE(d.run(e, 2));
  const std::vector<std::string> want = {"a:start@0",
                                         "b:start@0",
                                         "a:before@0",
                                         "b:before@0",
                                         "a:after@1",
                                         "b:after@1",
                                         "a:before@1",
                                         "b:before@1",
                                         "a:after@2",
                                         "b:after@2"};
  EXPECT_EQ(trace, want);
  // Already at the end: no step.
  trace.clear();
  EXPECT_TRUE(d.run(e, 2));
  EXPECT_TRUE(trace.empty());
}

TEST(Driver, AStopEndsTheRunAfterEveryHookSawTheStep) {
  dem::Engine e = two_particles();
  std::vector<std::string> trace;
  Tracer a("a", trace, 0, 3), b("b", trace, 0);
  Driver d;
  d.add(a);
  d.add(b);
  EXPECT_FALSE(d.run(e, 10));
  EXPECT_EQ(e.step_count(), 3);
  EXPECT_EQ(trace.back(), "b:after@3");
}

TEST(Driver, StepsRecordWhenAnyHookAsksAndGiveThePlainLoopsBits) {
  dem::Engine e = two_particles();
  std::vector<std::string> trace;
  Tracer every3("r", trace, 3);
  RecordSpy spy;
  Driver d;
  d.add(every3);
  d.add(spy);
  d.run(e, 7);
  const std::vector<bool> want = {false, false, true, false, false, true, false};
  EXPECT_EQ(spy.recorded, want);
  dem::Engine plain = two_particles();
  for (int k = 1; k <= 7; ++k) plain.step(k % 3 == 0);
  EXPECT_EQ(plain.state().z, e.state().z);
  EXPECT_EQ(plain.state().vz, e.state().vz);
}

}  // namespace
}  // namespace fingering::simulate

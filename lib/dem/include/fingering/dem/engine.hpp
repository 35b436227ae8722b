#pragma once
// The DEM engine: particles (ParticleState), the container (walls.hpp), neighbour lists with
// contact history (neighbor.hpp), the contact law (contact_law.hpp) and velocity Verlet for
// translation and rotation (as LIGGGHTS fix nve/sphere; step() and compute_forces()):
//   first half:  v += dt/2 F/m,  w += dt/2 T/I,  x += dt v
//   (forces at the new positions, with the half-step velocities)
//   second half: v += dt/2 F/m,  w += dt/2 T/I
// with I = 2/5 m r^2 and F the total force including gravity. step() advances one time step; record
// steps also keep every contact's force for output (snapshot(), contacts()) and the diagnostics.
//
// Index order: state() is in the engine's own order, which spatial sorting (sort_interval)
// changes at list rebuilds; input_index() maps it to the order the particles were given in, and
// snapshot(), contacts() and state_in_input_order() are in that order, whatever the sorting.
//
// Determinism: every loop over particles is independent per particle except the force sum.
// Pair forces go into one buffer per thread (contiguous particle blocks of equal list work, fixed
// by the lists), summed in thread order; so results are identical for the same thread count, and
// differ between thread counts only by the rounding of that sum.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fingering/dem/contact_law.hpp"
#include "fingering/dem/neighbor.hpp"
#include "fingering/dem/state.hpp"
#include "fingering/dem/walls.hpp"
#include "fingering/particles/snapshot.hpp"

namespace fingering::dem {

struct ByteWriter;
struct ByteReader;
namespace detail {
struct ContactArgs;  // contact_loop.hpp
}

struct SpeciesInfo {
  int type = 1;  ///< LIGGGHTS atom type written to snapshots
  double density = 2500.0;
  Material material;
};

/// Which build of the contact loop runs. The library is compiled for plain x86-64; the other
/// builds are compiled beside it and chosen at run time (docs/generator.md, determinism).
enum class ContactIsa : std::uint8_t {
  kAuto,      ///< the widest vector loop the CPU runs (kAvx512x8, kAvx2x4), else kPortable
  kPortable,  ///< scalar, plain x86-64 (SSE2): the reference results
  kAvx2,      ///< scalar, AVX2 encoding without fused multiply-adds: bit-identical to kPortable
  kAvx2Fma,   ///< scalar, AVX2 with fused multiply-adds: differs from kPortable in the last bits
  kAvx2x4,    ///< vector, 4 contacts at a time (AVX2): bit-identical to kPortable
  kAvx512x8,  ///< vector, 8 contacts at a time (AVX-512F): bit-identical to kPortable
};

/// The loop's name as `fingering simulate` prints it and the step bench takes it.
const char* contact_isa_name(ContactIsa isa);

/// The build that runs for `wanted` on this CPU (a build the CPU lacks, or a vector loop where
/// this compiler has none: the next narrower one, down to kPortable).
ContactIsa resolve_contact_isa(ContactIsa wanted);

struct EngineParams {
  ContainerGeometry container;
  std::vector<SpeciesInfo> species;
  Material wall_material;
  double restitution = 0.3, friction = 0.3, rolling_friction = 0.0;
  double wall_restitution = 0.3, wall_friction = 0.3, wall_rolling_friction = 0.0;
  /// LIGGGHTS' limitForce for particle and wall contacts alike: the normal force is clipped at 0
  /// (contact_law.hpp, PairConstants::fn_floor). Off by default, as in LIGGGHTS.
  bool limit_force = false;
  double gravity = 9.81;  ///< magnitude, along -z
  double dt = 1e-5;
  double skin = 2e-4;
  /// Spatial sorting, as LIGGGHTS' `atom_modify sort N`: the particles are reordered by
  /// neighbour cell at prime() and then at the first list rebuild on or after each multiple of
  /// this many steps (neighbor.hpp); 0: never. Outputs keep the order the particles were given
  /// in (input_index()).
  std::int64_t sort_interval = 0;
  int threads = 1;
  /// Below this many particles the loops run serially (a parallel region costs microseconds,
  /// far more on a loaded machine); the choice is fixed per run, so determinism holds.
  std::size_t min_parallel_particles = 2000;
  ContactIsa contact_isa = ContactIsa::kAuto;
};

struct Diagnostics {
  double kinetic_energy = 0.0;  ///< translational + rotational, J
  std::size_t contacts = 0;     ///< pair contacts (overlap > 0)
  std::size_t wall_contacts = 0;
  double max_overlap = 0.0;                                    ///< m
  std::array<std::array<double, 3>, kWallCount> wall_force{};  ///< force ON each wall, N
};

class Engine {
 public:
  Engine(EngineParams params, ParticleState state);

  /// Builds the lists and evaluates the forces at the current state without advancing the
  /// contact history (as LIGGGHTS' setup), so that the first step has F(t0).
  void prime();
  /// One velocity-Verlet step. record: keep contact forces and diagnostics of this step.
  void step(bool record = false);

  double time() const { return static_cast<double>(step_) * params_.dt; }
  std::int64_t step_count() const { return step_; }
  void set_step(std::int64_t s) { step_ = s; }
  /// Replaces the container (e.g. switches vibration on after settling).
  void set_container(const ContainerGeometry& g);

  const EngineParams& params() const { return params_; }
  /// The build of the contact loop this engine runs (resolved from params().contact_isa).
  ContactIsa contact_isa() const { return isa_; }
  ParticleState& state() { return s_; }
  const ParticleState& state() const { return s_; }
  NeighborList& lists() { return lists_; }
  const NeighborList& lists() const { return lists_; }
  const Container& container() const { return box_; }

  /// Diagnostics of the last record step (kinetic energy: of the current state).
  Diagnostics diagnostics() const;
  /// Elastic energy of the normal springs plus gravitational potential energy, J (tests).
  double potential_energy() const;
  double kinetic_energy() const;
  /// The current state (record step required for contacts), particles in input order (the
  /// order of the ParticleState the engine was made with); contact rows by the first particle's
  /// input place, each pair once with its earlier particle as i, as without sorting.
  particles::Snapshot snapshot() const;
  particles::Contacts contacts() const;
  /// For each index of state(): its place in the input order (identity until a sort).
  const std::vector<std::uint32_t>& input_index() const { return input_index_; }
  /// The state with the particles in input order (to make another engine of it).
  ParticleState state_in_input_order() const;
  /// Bytes held by the engine (state, lists, buffers).
  std::size_t bytes() const;

  /// The hot state (particles, forces, lists with their contact springs, clock) into `w`;
  /// restore() into an engine made with the same parameters continues bit for bit. The
  /// external force is its setter's to save (the gas coupling's restart). InputError naming
  /// r.where for arrays of unequal length or lists that do not fit the particles.
  /// with_order: the stream ends with the input order and the next sort's step (checkpoint
  /// version 4); without (older checkpoints, made before sorting), the order is the identity.
  void save(ByteWriter& w) const;
  void restore(ByteReader& r, bool with_order = true);

  /// External per-particle force, linear in the particle's own velocity, added at every force
  /// evaluation until replaced: f_i = force[3i..3i+2] - damping[i] v_i (N). The gas coupling
  /// Indexed as state() is when set; a sort later permutes it with the particles.
  /// (docs/gas.md) sets it once per coupling interval: force = Eq. 6's pressure force plus
  /// K_p u_f, damping = K_p, so the drag acts on the current velocity (CFDEM's implicit DEM
  /// drag). Empty arrays (the default) switch it off and leave the DEM bit-identical.
  void set_external_force(std::vector<double> force, std::vector<double> damping);
  const std::vector<double>& external_force() const { return ext_force_; }
  const std::vector<double>& external_damping() const { return ext_damping_; }

 private:
  // engine_forces.cpp: the contact blocks on every thread, then each thread's share summed
  // (sum_forces: buffers in thread order, gravity, the external force, the Verlet kick).
  template <bool Record, bool Kick>
  void compute_forces();
  template <bool Kick>
  void sum_forces(std::size_t tid, std::size_t nt);
  void reduce_diagnostics();  ///< record steps: the threads' wall forces and counts
  detail::ContactArgs contact_args(const Plane* planes, const double* wall_pos, double t);
  bool parallel() const { return threads_ > 1 && s_.size() >= params_.min_parallel_particles; }
  /// Rebuilds the lists, sorting when asked, and permutes what the engine keeps per particle
  /// beside the state (input order, external force) as the lists sorted it.
  void build_lists(bool sort);

  EngineParams params_;
  Container box_;
  ParticleState s_;
  NeighborList lists_;
  std::vector<PairConstants> pair_table_;  ///< species x species
  std::vector<PairConstants> wall_table_;  ///< per species
  std::int64_t step_ = 0;
  int threads_ = 1;
  ContactIsa isa_ = ContactIsa::kPortable;
  std::vector<std::vector<double>> buf_;  ///< per thread: 6 per particle (force, torque)
  /// Per thread: the vector loop's scratch (contact_loop.hpp, ContactScratch).
  std::vector<std::vector<double>> scratch_d_;
  std::vector<std::vector<std::int32_t>> scratch_n_;
  bool rolling_ = false;       ///< some pair has rolling friction: the vector loops do not do it
  bool uniform_pairs_ = true;  ///< all species pairs share one set of contact constants
  std::vector<std::size_t> block_;  ///< thread q runs particles [block_[q], block_[q+1])
  std::vector<std::size_t> reach_;  ///< thread q's buffer is used for [block_[q], reach_[q])
  // Record-step outputs.
  bool recorded_ = false;
  std::vector<double> pair_force_, wall_force_entry_;
  std::vector<std::uint8_t> pair_periodic_;
  std::vector<std::array<double, 3 * kWallCount + 1>> thread_walls_;  // + max overlap
  std::vector<std::array<std::size_t, 2>> thread_counts_;
  Diagnostics diag_;
  std::vector<double> ext_force_, ext_damping_;  ///< see set_external_force
  std::vector<std::uint32_t> input_index_;       ///< see input_index()
  std::int64_t next_sort_ = 0;                   ///< the first rebuild at or after this step sorts
};

}  // namespace fingering::dem

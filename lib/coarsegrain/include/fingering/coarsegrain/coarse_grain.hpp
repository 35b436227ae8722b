#pragma once
// Coarse-grained continuum fields of one particle snapshot (Weinhart, Thornton & Luding; the
// paper's Appendix B, Eqs. B1-B5) on a 0D, 1D, 2D or 3D grid.
//
// What a field on a reduced grid means: the grid keeps some axes ("z": a 1D profile, "xz": a 2D
// map, "xyz": 3D) and averages over the others across the region (the box by default). A 1D
// profile f(z) is (1/A) int int f3(x, y, z) dx dy over the region's x-y cross-section A, where
// f3 is the 3D coarse-grained field and each particle (contact) is counted when its centre (the
// part of its branch vector) lies inside the region along the averaged axes; its kernel is then
// integrated over those axes in full (the marginal kernel psi_D of kernel.hpp), so a kernel that
// reaches past a side wall still counts wholly. Hence sum(density * cell volume) = total mass
// exactly, up to the part of the kernels that sticks out along the grid axes.
//
// Sign conventions (compression positive, as the kinetic part):
//   contact stress  sigma_c = - sum_contacts f_i ⊗ b_i int_0^1 psi(r - r_i - s b_i) ds      (Eq.
//   B5)
//     with f_i the force on particle i from its partner j (or from the wall) and b_i = r_j - r_i
//     the branch vector from i to j (to the contact point for a wall contact). Each row of
//     particles::Contacts is one contact and is counted once (Eq. B5's 1/2 sum over i,j counts
//     each pair twice). A repulsive contact gives a positive normal stress.
//   kinetic stress  sigma_k = + sum_i m_i v'_i ⊗ v'_i psi(r - r_i)
//     (Eq. B5 prints a minus sign here; with compression positive both parts carry the same sign,
//     as in MercuryCG).  v'_i = v_i - u(r_i): the fluctuation about the CG velocity at the
//     particle, interpolated (multilinearly) from the grid after a first pass; or about u(r) at
//     the field point, sum m v v psi - rho u u (KineticReference::kFieldPoint).
//   total stress sigma = sigma_k + sigma_c, pressure P = tr(sigma) / 3.
// Units: SI throughout (kg/m^3, kg/(m^2 s), m/s, Pa); solid fractions are dimensionless.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/coarsegrain/kernel.hpp"
#include "fingering/particles/snapshot.hpp"
#include "fingering/particles/snapshot_source.hpp"

namespace fingering::coarsegrain {

/// Which of x, y, z carry grid points; the others are averaged over the region.
using AxisMask = std::array<bool, 3>;

/// Parses a grid name: letters x, y, z, each at most once and in that order ("z", "xz", "xyz",
/// "xy", "yz", "x", "y"), or "o" for no grid axis (one value for the whole region). Throws
/// InputError naming `what` otherwise.
AxisMask parse_axes(std::string_view text, std::string_view what);
/// "xz", "z", "o", ...
std::string to_string(const AxisMask& axes);

struct GridOptions {
  /// Grid axes; default: a 1D profile in z averaged over the x-y cross-section.
  AxisMask axes{false, false, true};
  /// Cells per grid axis (ignored on averaged axes and where spacing_m is set).
  std::array<int, 3> cells{1, 1, 100};
  /// Cell size in m per grid axis; 0 = use `cells`. Otherwise the count is
  /// max(1, round(extent / spacing)) and the spacing is adjusted so the cells fill the extent.
  std::array<double, 3> spacing_m{0.0, 0.0, 0.0};
  /// [lo, hi] in m; default the snapshot's box. Along grid axes: the extent of the grid (points at
  /// cell centres). Along averaged axes: the averaging window.
  std::optional<particles::Box> region;
};

/// Reference velocity of the kinetic-stress fluctuation v'.
enum class KineticReference {
  kParticle,    ///< v'_i = v_i - u(r_i), u interpolated from the grid after a first pass (default)
  kFieldPoint,  ///< v'_i = v_i - u(r) at each field point r: sum m v v psi - rho u u (one pass)
};

struct Options {
  KernelType kernel = KernelType::kHeaviside;  ///< the paper's choice (Appendix B)
  /// Kernel width w in m (Heaviside: sphere radius; Gaussian: standard deviation, cut at 3w;
  /// Lucy: support radius c). The default ~1.2-1.7 particle diameters of the paper's beds.
  double width_m = 2.0e-3;
  GridOptions grid;
  /// Periodic box axes, in addition to the snapshot box's own flags (Box::periodic, from 'pp' in
  /// a dump header): contact branch vectors use the minimum image; on a periodic averaged axis
  /// every particle and all of each branch counts; on a periodic grid axis a kernel that crosses
  /// the box face wraps around (needs a support below half the box size there).
  std::array<bool, 3> periodic{false, false, false};
  KineticReference kinetic_reference = KineticReference::kParticle;
  /// Threads (>= 1; OpenMP, core/parallel.hpp). Results are bit-identical for any count: each
  /// thread owns a slab of grid points and sums the particles in their order.
  int threads = 1;
};

/// The grid of a result: points at cell centres, x index fastest.
struct Grid {
  AxisMask axes{false, false, true};
  std::array<int, 3> n{1, 1, 1};                   ///< points per axis (1 on averaged axes)
  particles::Box region;                           ///< grid extent / averaging window, m
  std::array<double, 3> spacing_m{0.0, 0.0, 0.0};  ///< cell size; region extent on averaged axes
  std::array<Eigen::VectorXd, 3> coordinate_m;     ///< cell centres, m; empty on averaged axes

  int dims() const { return int(axes[0]) + int(axes[1]) + int(axes[2]); }
  std::size_t size() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
  /// Flat index of point (ix, iy, iz); pass 0 for averaged axes.
  std::size_t index(int ix, int iy, int iz) const {
    return std::size_t(ix) +
           std::size_t(n[0]) * (std::size_t(iy) + std::size_t(n[1]) * std::size_t(iz));
  }
  /// Volume a point stands for: product of spacing_m (m^3), so sum(density) * cell_volume = mass.
  double cell_volume_m3() const { return spacing_m[0] * spacing_m[1] * spacing_m[2]; }
  bool operator==(const Grid& other) const;
};

/// The grid that `options` describe for `box`; throws InputError for bad cell counts, spacings or
/// an empty region.
Grid make_grid(const GridOptions& options, const particles::Box& box);

using ScalarField = Eigen::ArrayXd;
/// One row per grid point, column a = component a (x, y, z).
using VectorField = Eigen::Array<double, Eigen::Dynamic, 3>;
/// One row per grid point, column 3a + b = component ab (see component()).
using TensorField = Eigen::Array<double, Eigen::Dynamic, 9>;
constexpr int component(int a, int b) { return 3 * a + b; }

/// Coarse-grained fields on `grid`; every array has grid.size() rows.
struct Fields {
  Grid grid;
  KernelType kernel = KernelType::kHeaviside;
  double width_m = 0.0;
  std::size_t snapshots = 0;  ///< 1, or the number of snapshots averaged
  double time_s = 0.0;        ///< snapshot time (mean time for an average)
  std::string source;         ///< first snapshot's source, for messages

  ScalarField density_kg_per_m3;                      ///< sum m psi (Eq. B1)
  ScalarField solid_fraction;                         ///< sum V psi, V = 4/3 pi r^3 (Eq. B2)
  std::map<int, ScalarField> solid_fraction_by_type;  ///< the same per particle type (key 0 when
                                                      ///< the snapshot has no types)
  VectorField momentum_kg_per_m2_s;                   ///< sum m v psi (Eq. B3)
  VectorField velocity_m_per_s;  ///< momentum / density (Eq. B4); 0 where !has_mass
  Eigen::Array<bool, Eigen::Dynamic, 1> has_mass;  ///< density > 0
  TensorField kinetic_stress_pa;                   ///< zero unless with_velocity
  TensorField contact_stress_pa;                   ///< zero unless with_contacts
  TensorField stress_pa;                           ///< kinetic + contact
  ScalarField pressure_pa;                         ///< tr(stress) / 3
  bool with_velocity = false;  ///< the snapshot had velocities (momentum, kinetic stress)
  bool with_contacts = false;  ///< contacts were given (contact stress)
};

/// Coarse-grains one frame checked by its particles::SnapshotSource (particles::check_frame):
/// the snapshot and every contact set of the same step, each row matched to its particles
/// (frame.matches). An empty frame.contacts means no contact stress (with_contacts false).
/// A row flagged `periodic` by the dump uses the minimum image of its branch vector along every
/// axis where that is shorter, as do all rows along the axes of Options::periodic.
/// What check_frame guarantees is not checked again; this throws InputError, naming the
/// snapshot's source or the contact row's file and line, for what coarse-graining needs beyond
/// it: no radius or mass column, a wall contact without a contact point, a branch vector longer
/// than 1.5 (r_i + r_j) (1.5 r_i to a wall), a periodic axis of an empty box; and for bad
/// options.
Fields coarse_grain(const particles::Frame& frame, const Options& options);

/// A snapshot and contact sets built in code (any number of sets, e.g. the pair contacts and
/// the wall contacts, which LIGGGHTS dumps to separate files): copied into a Frame, checked with
/// particles::check_frame (InputError naming the snapshot or the contact row: unequal columns,
/// non-finite values, unknown or duplicate ids, a step mismatch), then coarse_grain(frame).
Fields coarse_grain(const particles::Snapshot& snapshot,
                    std::span<const particles::Contacts> contacts,
                    const Options& options);

/// One set of contacts, or none (nullptr).
inline Fields coarse_grain(const particles::Snapshot& snapshot,
                           const particles::Contacts* contacts,
                           const Options& options) {
  if (contacts == nullptr)
    return coarse_grain(snapshot, std::span<const particles::Contacts>{}, options);
  return coarse_grain(snapshot, std::span<const particles::Contacts>(contacts, 1), options);
}

/// Time average of fields on one grid: the arithmetic mean of density, solid fractions,
/// momentum and both stresses (each snapshot's kinetic stress taken about its own CG velocity);
/// the averaged velocity is <momentum> / <density> (mass-weighted), and the pressure is recomputed
/// from the mean stress. Throws InputError when a grid differs from the first one (the box moved:
/// set GridOptions::region) or the kernels differ.
class TimeAverage {
 public:
  void add(const Fields& fields);
  std::size_t count() const { return count_; }
  /// Throws InputError when nothing was added.
  Fields result() const;

 private:
  Fields sum_;
  std::size_t count_ = 0;
};

/// Coarse-grains each snapshot (with the contact sets contacts[i] when contacts is not empty; it
/// must then have one entry per snapshot) and returns the time average.
Fields coarse_grain_average(std::span<const particles::Snapshot> snapshots,
                            std::span<const std::vector<particles::Contacts>> contacts,
                            const Options& options);

}  // namespace fingering::coarsegrain

#pragma once
// The dump front end's analysis (`fingering dumps`), from a SnapshotSource to typed results:
// per snapshot the phases, the interface z(x), coarse-grained 1D profile and x-z map (Appendix B)
// and the pressure at the interface (Appendix D); over the run the shared growth analysis of
// z(x, t) (lib/growth), the yield parameter Y(t) with the onset test (Eq. 18, Fig. 12), and time
// averages of the fields. Writing results.h5 is lib/results' job (results/dumps_io.hpp).
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/interface_history.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/growth/interface_analysis.hpp"
#include "fingering/imaging/interface.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "fingering/phases/phases.hpp"
#include "fingering/theory/rheology.hpp"

namespace fingering::dumps {

/// What z(x) is found in: a picture of the snapshot, to which the interface rule applies, or
/// the particles' volume fractions.
enum class InterfaceMethod {
  kRender,     ///< the slab rendered to an image, then the image front end's rule (the paper)
  kParticles,  ///< per column, where the heavy volume fraction crosses 0.5
};

struct SnapshotOptions {
  phases::PhaseRule rule;
  InterfaceMethod interface = InterfaceMethod::kRender;
  /// kRender: the interface rule applied to the rendered slab, the same selector as the image
  /// front end's (imaging::ExtractOptions::rule), with its default.
  imaging::InterfaceRule interface_rule = imaging::ExtractOptions{}.rule;
  double render_px_per_m = 4000;  ///< kRender resolution (4 px/mm)
  int wall_px = 10;               ///< kRender: rendered columns disregarded at each side wall
  double column_m = 2e-3;         ///< kParticles column width
  double bin_m = 1e-3;            ///< kParticles bin height
  coarsegrain::KernelType kernel = coarsegrain::KernelType::kHeaviside;
  double cg_width_m = 2e-3;  ///< coarse-graining width w
  double cg_dz_m = 1e-3;     ///< spacing of the z profile
  double cg_cell_m = 4e-3;   ///< cell size of the x-z map
  int threads = 1;           ///< coarse-graining threads (results do not depend on it)
  bool keep_render = false;  ///< keep the grey rendering (kRender) for figures
  std::string render_px_per_m_name = "render resolution";  ///< how messages name it
};

/// The gas void fraction of a coupled run on its own grid, averaged over y: the x-z map of
/// epsilon_f that the run's drag saw (the coarse-grained map is computed from the particles
/// instead). Empty when the frame had no gas.
struct GasVoidMap {
  int nx = 0, nz = 0;
  /// The grid's corner in the snapshot's coordinates (z moves with the container).
  double x0_m = 0, z0_m = 0;
  double dx_m = 0, dz_m = 0;          ///< cell size
  std::vector<double> void_fraction;  ///< [z, x], x fastest, mean over the ny cells of a column
  bool empty() const { return void_fraction.empty(); }
  /// Same grid (cells and spacing; the corner may move with the vibration).
  bool same_grid(const GasVoidMap& o) const {
    return nx == o.nx && nz == o.nz && dx_m == o.dx_m && dz_m == o.dz_m && x0_m == o.x0_m;
  }
};

/// Averages the gas void fraction over y (the ny cells of each x-z column are equal in volume,
/// so the plain mean is the volume mean). Empty for an empty gas. InputError naming `what` for
/// a field whose size does not match its cells.
GasVoidMap gas_void_map(const particles::GasFields& gas, const std::string& what);

/// What one snapshot contributes; small (profiles, a map, one row of z).
struct SnapshotAnalysis {
  double time_s = 0;
  std::int64_t step = 0;
  std::string source;
  std::vector<double> x_m,
      z_m;  ///< interface columns from the region's left face, heights above its bottom
  std::vector<std::uint8_t> valid;
  double box_width_m = 0;
  coarsegrain::Fields profile;  ///< 1D in z
  coarsegrain::Fields map;      ///< 2D in x-z
  double pressure_interface_pa = 0;
  double interface_height_m = 0;  ///< mean over the valid columns
  double solid_fraction_bulk = 0;
  bool with_contacts = false;
  GasVoidMap gas;  ///< the run's own gas void fraction, when the snapshot source had it
  cv::Mat grey;    ///< rendered slab (keep_render and kRender only)
};

/// Analyses one checked frame on `region` (phases::analysis_region of the run's first
/// snapshot). Throws InputError naming the snapshot for a missing column the analysis needs or a
/// snapshot without an interface between heavy and light particles.
SnapshotAnalysis analyse_snapshot(const particles::Frame& frame,
                                  const particles::Box& region,
                                  const SnapshotOptions& options);

struct Options {
  SnapshotOptions snapshot;
  growth::AnalysisOptions analysis;
  theory::YieldOptions yield;
  /// λ_c for Y, m; 0 = from the spectra (the fastest-growing mode).
  double lambda_c_m = 0;
  bool time_average = false;     ///< also average the fields over all snapshots
  std::size_t renders_kept = 3;  ///< first, middle and last snapshot are kept for figures
};

struct Analysis {
  /// Per snapshot, in time order. Only the kept renders hold a grey image.
  std::vector<SnapshotAnalysis> snapshots;
  InterfaceHistory history;
  growth::InterfaceAnalysis growth;
  double lambda_c_m = 0;                      ///< used for Y (0: none)
  std::string lambda_c_source;                ///< "given" or "spectra (fastest-growing mode)"
  std::vector<double> pressure_interface_pa;  ///< per snapshot; NaN without contacts
  theory::YieldSeries yield;
  double solid_fraction_mean = 0;  ///< mean over snapshots of the bulk phi
  std::optional<coarsegrain::Fields> profile_average, map_average;  ///< Options::time_average
  std::vector<std::size_t> kept_renders;                            ///< indices into snapshots
  std::vector<std::int64_t> unmatched_contact_steps;  ///< contact steps no snapshot had
  /// Mean heights of the heavy and light particles in the first snapshot, and whether the heavy
  /// phase lies below the light one there (a swapped type assignment, most likely).
  double heavy_mean_z_at_start_m = 0, light_mean_z_at_start_m = 0;
  bool heavy_below_light_at_start = false;
};

/// Streams every frame of `source` through analyse_snapshot(), then the shared growth analysis
/// of z(x, t) and Y(t). Throws InputError for fewer than two snapshots, repeated times, or a box
/// that changes between snapshots (two runs mixed).
Analysis analyse(particles::SnapshotSource& source,
                 const Options& options,
                 Progress* progress = nullptr);

}  // namespace fingering::dumps

#pragma once
// From particles to phases and the interface (the simulation side of paper Sec. 2D):
//  - which particles are heavy and which light (by type, radius or density);
//  - the slab rendered onto the x-z plane as a phase image, as the paper renders its simulations
//    with ParaView, so the image front end's interface rules apply unchanged;
//  - a particle-based interface: per column of width dx, the height where the heavy volume
//    fraction crosses 0.5.
// SI units throughout.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fingering/particles/snapshot.hpp"

namespace fingering::phases {

/// How heavy and light particles are told apart. Exactly one criterion is used:
///  - types: heavy_types / light_types (a type in neither list is an error);
///  - radius_threshold_m > 0: heavy if r < threshold (heavy particles are the small ones);
///  - density_threshold_kg_m3 > 0: heavy if density > threshold.
struct PhaseRule {
  std::vector<int> heavy_types;
  std::vector<int> light_types;
  double radius_threshold_m = 0;
  double density_threshold_kg_m3 = 0;
  /// How messages name the criteria (the CLI passes its flags, e.g. "--heavy-type").
  struct Names {
    std::string heavy_types = "heavy types", light_types = "light types";
    std::string radius_threshold = "radius threshold", density_threshold = "density threshold";
  } names{};
};

/// Throws InputError when the rule has no criterion ("<heavy>/<light>: required (or <radius> or
/// <density>) to tell heavy from light particles") or several, or a type below 1 (LIGGGHTS
/// types start at 1), with the rule's names; callers
/// check it before reading any snapshot, classify() again.
void validate(const PhaseRule& rule);

/// Throws InputError when the rule is ambiguous (validate()), when a particle's
/// type is in neither list ("<source>: particle id 17 has type 3, in neither heavy types nor
/// light types", with the rule's names), or when the snapshot lacks the column the rule needs.
/// Returns 1 for heavy, 0 for light, per particle.
std::vector<std::uint8_t> classify(const particles::Snapshot& s, const PhaseRule& rule);

struct RenderOptions {
  double px_per_m = 2000;  ///< image resolution (2 px/mm)
  /// Region rendered, m; defaults (lo == hi) to the snapshot's box in x and z.
  double x_lo = 0, x_hi = 0, z_lo = 0, z_hi = 0;
  /// The slab along y whose particles are seen, m: only the part of each sphere's chord inside
  /// [y_lo, y_hi] counts. lo == hi (the default): the whole depth.
  double y_lo = 0, y_hi = 0;
  /// How messages name px_per_m (the CLI passes its flag).
  std::string px_per_m_name = "render resolution";
};

/// The slab seen along y: each sphere contributes its chord length through the slab to its phase
/// at every pixel it covers; a pixel is heavy where the heavy thickness exceeds the light one.
/// Empty pixels (gaps, the air above the bed) take the phase of the pixel above them, so the air
/// above the heavy layer counts as heavy and a gap inside the light layer as light.
/// Returns CV_8U, 255 = heavy, 0 = light; row 0 is the top (z_hi).
cv::Mat render_heavy_mask(const particles::Snapshot& s,
                          const std::vector<std::uint8_t>& heavy,
                          const RenderOptions& options);

/// Grey rendering for figures: heavy 200, light 50, empty 0 (row 0 = top).
cv::Mat render_grey(const particles::Snapshot& s,
                    const std::vector<std::uint8_t>& heavy,
                    const RenderOptions& options);

/// The heavy mask of render_heavy_mask() from a render_grey() image, so a caller that needs both
/// renders the slab once.
cv::Mat heavy_mask_from_grey(const cv::Mat& grey);

/// The region an analysis of this run uses: the snapshot's box, with x (and y) narrowed to where
/// the particles are unless periodic along it. LIGGGHTS boxes are usually a little larger than
/// the container (mesh walls must stay inside), and averaging over the empty margins would dilute
/// phi and sigma and shift the wall modes. Taken from the first snapshot, so every snapshot of a
/// run is analysed on the same grids. z keeps the box's extent (the bed's free surface moves).
particles::Box analysis_region(const particles::Snapshot& s);

struct ParticleInterface {
  std::vector<double> x_m;          ///< column centres, from x_lo
  std::vector<double> z_m;          ///< height where the heavy fraction falls below 0.5, from z_lo
  std::vector<std::uint8_t> valid;  ///< 0 where the column has no crossing
};

/// Per column of width dx_m, heavy volume fraction in bins of height dz_m scanning down from the
/// top; z is the first crossing of 0.5, interpolated linearly between bin centres. Bins are
/// filled by particle centres (volume to the bin of the centre).
ParticleInterface particle_interface(const particles::Snapshot& s,
                                     const std::vector<std::uint8_t>& heavy,
                                     double dx_m,
                                     double dz_m,
                                     double x_lo,
                                     double x_hi,
                                     double z_lo,
                                     double z_hi);

}  // namespace fingering::phases

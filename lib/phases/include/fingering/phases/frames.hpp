#pragma once
// The particles seen as a camera sees them, written as frames (`fingering render`): each
// snapshot's slab behind the front wall rendered as an 8-bit frame, heavy bright and light dark,
// in a frame folder with its timestamps, so that `fingering images` analyses a generated run as
// it analyses an experiment's camera frames. This is the cross-check of the two front ends
// (docs/generator.md, "images vs dumps").
//
// It lives in phases because it is the slab rendering (render_grey) applied to a run; imaging
// knows nothing of particles, and only its frame-file writer is used here.
//
// Folder written (atomically as a whole: built in a hidden folder beside the target and moved
// into place when every frame is done, so an error half-way leaves the target untouched):
//   frame_0000.png ...  one per snapshot in time order (8-bit grey, row 0 = the top)
//   times.csv           header "time_s", then each frame's snapshot time in s (--timestamps)
//   render.json         provenance: inputs, region, resolution, slab, greys, per-frame source
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fingering/particles/snapshot_source.hpp"
#include "fingering/phases/phases.hpp"

namespace fingering {
class Progress;
}

namespace fingering::phases {

struct FrameRenderOptions {
  PhaseRule rule;
  double px_per_m = 4000;  ///< frame resolution (4 px/mm)
  /// Depth of the slab seen through the front wall (the region's y_lo face), m: only the part of
  /// each sphere within this depth is seen. 0: the whole depth (the frame's phases are then
  /// exactly those of `fingering dumps --interface render` at the same resolution).
  double slab_depth_m = 0;
  std::uint8_t heavy_grey = 200, light_grey = 50;
  bool force = false;        ///< write into a non-empty folder (our files in it are replaced)
  std::string command_line;  ///< recorded in render.json
  /// How messages name the settings (the CLI passes its flags, e.g. "--out").
  struct Names {
    std::string out = "output folder", force = "force", px_per_m = "resolution";
    std::string slab_depth = "slab depth";
  } names{};
};

struct FrameRenderSummary {
  std::size_t frames = 0;
  int width_px = 0, height_px = 0;
  particles::Box region;    ///< rendered region (analysis_region of the first snapshot)
  double slab_depth_m = 0;  ///< as used (the whole depth when 0 was asked)
  double t_first_s = 0, t_last_s = 0;
  double fps = 0;        ///< (frames - 1) / (t_last - t_first)
  bool uniform = false;  ///< frame intervals equal to 1e-6 relative (then fps is exact)
  std::vector<std::string> inputs;
};

/// One snapshot's frame: render_grey() of the slab on `region`; pixels no particle covers (gaps,
/// the air above the bed) take the phase of the pixel above them, as heavy_mask_from_grey()
/// decides (the air above the bed is heavy); then heavy_grey / light_grey. CV_8U, row 0 = top.
cv::Mat camera_frame(const particles::Snapshot& s,
                     const std::vector<std::uint8_t>& heavy,
                     const particles::Box& region,
                     const FrameRenderOptions& options);

/// Renders every snapshot of `source` into `folder` (layout above). The folder must not exist,
/// or be empty, unless options.force; its parent must exist. InputError (naming the option by
/// `names`, or the snapshot) for a bad option, a snapshot without a time, a repeated time, fewer
/// than two snapshots; nothing appears at `folder` then. `progress` may be null.
FrameRenderSummary render_frames(particles::SnapshotSource& source,
                                 const std::filesystem::path& folder,
                                 const FrameRenderOptions& options,
                                 Progress* progress = nullptr);

}  // namespace fingering::phases

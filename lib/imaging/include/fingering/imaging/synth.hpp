#pragma once
// Synthetic frames of a growing multi-mode interface with known n(k), for tests, benchmarks and
// for users who want to validate their set-up (`fingering synth frames`).
//
// Model (docs/imaging.md): heavy particles above, light below the interface
//   z(x, t) = z0 + sum_m a_m(t) cos(2 pi m x / L + phi_m),
//   a_m(t)  = sqrt(p_m^2 + (A0_m exp(n_m t))^2),
// x from the left side wall, L the wall-to-wall width, z above the frame's bottom edge. Each mode
// sits on a noise plateau p_m and then grows exponentially; the plateau and the exponential meet
// at the onset t_on = ln(p_m / A0_m) / n_m (the paper's onset construction, Section 3 / Fig. 12).
// Mode numbers m need not be integers (modes that do not fit the analysed window: the spectral
// leakage trap of docs/paper-notes.md). Rates differ per mode. A side-wall mode (`wall`) is
// a_m(t) s_m cos(pi m x / L) instead, s_m = sign of cos(phi_m): zero slope at both walls, k =
// m/(2L); odd m have no period that fits the box. Optional fluctuations: sum_{j=1..J} xi_j(t)
// cos(pi j x / L), each xi_j an AR(1) process in frames with correlation exp(-dt / tau) (white for
// tau = 0), all together `fluct_rms_m` rms over x, drawn from the seed (a granular interface's own
// time-correlated jitter).
//
// Frame layout: `wall_px` columns of near-black wall at both sides inside the frame; the box
// interior (ROI x = wall_px, y = 0, w = width_px - 2 wall_px, h = height_px) holds the particles:
// discs of the two diameters, heavy bright grey (~200 +- 30 of 255), light dark (~50 +- 20), with
// darker interstices, Gaussian pixel noise and saturated specular highlights in both phases. The
// grains move with the material: each is displaced vertically by the interface's displacement,
// decaying as exp(-k |z - z0|) per mode, so it keeps its phase (docs/imaging.md, "Grain
// texture").
// Optionally a mushroom cap on the deepest heavy finger makes the interface multi-valued.
// Everything is deterministic from `seed` (std::mt19937_64 per frame, seeded from seed and the
// frame index, so frames can be rendered in any order on any number of threads).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fingering/imaging/interface.hpp"

namespace fingering {
class Progress;
}

namespace fingering::imaging {

struct SynthMode {
  double m = 3.0;           ///< mode number on the wall-to-wall width L (cycles per L)
  double n_per_s = 1.7;     ///< growth rate n_m
  double a0_m = 1e-6;       ///< A0_m: amplitude of the exponential branch at t = 0
  double plateau_m = 1e-4;  ///< p_m: the noise plateau
  double phase_rad = 0.0;   ///< phi_m
  bool wall = false;        ///< side-wall mode cos(pi m x / L) (k = m / (2L)), see above

  double amplitude_m(double t_s) const;       ///< a_m(t)
  double onset_s() const;                     ///< ln(p_m / A0_m) / n_m
  double k_per_m(double box_width_m) const {  ///< cycles per m
    return wall ? m / (2.0 * box_width_m) : m / box_width_m;
  }
};

/// Which family the default modes belong to: kWall (a bed between side walls, the images'
/// and dumps' default basis) or kBox (a periodic x: cos(2 pi m x / L + phi_m)).
enum class ModeBasis { kWall, kBox };

/// The default modes, with an Eq. (10)-shaped n(k) peaking at k_c = m_c / L (the box mode number
/// m_c, so k_c does not depend on the basis) with n(k_c) = n_c:
/// n^2 + B K^2 n - G K = 0 with B = n_c / K_c^2 and G = 2 n_c^2 / K_c, which puts dn/dK = 0 at
/// K_c. kWall: side-wall modes w3, w4, w6, w8, w10, w12 (k = m / 2L: the box modes 2..6 plus
/// the odd mode w3, which no periodic interface has, so a wall interface is told from a periodic
/// one); kBox: box modes 2..6. One A0 for all modes, chosen so the k_c mode has its onset at
/// `onset_c_s`; all plateaus `plateau_m`; phases uniform in [0, 2 pi) from `seed` (a wall mode
/// takes the sign of cos(phase)). Defaults resemble the paper: L = 200 mm gives
/// k_c = 0.015 mm^-1, n(k_c) = 1.7 s^-1, onsets 3.0 s (k_c) to 3.4 s (w3) or 3.6 s (box 2).
std::vector<SynthMode> paper_like_modes(std::uint64_t seed,
                                        double n_c = 1.7,
                                        double m_c = 3.0,
                                        double onset_c_s = 3.0,
                                        double plateau_m = 1.5e-4,
                                        ModeBasis basis = ModeBasis::kWall);

/// "wall" when every mode is a wall mode, "box" when none is, "mixed" otherwise (truth.json).
std::string modes_basis_name(const std::vector<SynthMode>& modes);

/// Modes from the text "m:n:A0_mm:plateau_mm[:phase_rad],..." (the CLI's --modes): m the mode
/// number ("w5": the side-wall mode cos(5 pi x / L)), n in 1/s, A0 and the plateau in mm, the
/// phase in rad (drawn from `seed` when left out; drawn for every entry, so later entries do not
/// depend on whether earlier ones gave theirs). Errors name "<what> entry <i>".
std::vector<SynthMode> parse_modes(const std::string& text,
                                   std::uint64_t seed,
                                   const std::string& what = "modes");

/// n(m) of paper_like_modes (m a box mode number, m / 2 for a wall mode): n_c * f(m / m_c), f(x) =
/// -x^2/2 + sqrt(x^4/4 + 2x).
double paper_like_rate(double m, double n_c = 1.7, double m_c = 3.0);

struct SynthOptions {
  int width_px = 808;  ///< frame width, walls included (808 = 200 mm at 4 px/mm + 2 walls)
  int height_px = 640;
  double px_per_m = 4000.0;
  int wall_px = 4;     ///< near-black wall strip at each side, inside the frame
  double z0_m = -1.0;  ///< mean interface height above the frame bottom; < 0: mid-height
  std::vector<SynthMode> modes = paper_like_modes(1);

  std::size_t frames = 150;
  double fps = 25.0;

  double fluct_rms_m = 0.0;  ///< rms over x of the AR(1) fluctuations (0: none)
  double fluct_tau_s = 0.0;  ///< their correlation time (0: white in time)
  int fluct_modes = 20;      ///< wall modes j = 1..J that carry them

  double d_heavy_m = 1.16e-3;  ///< the paper's simulation particles
  double d_light_m = 1.70e-3;
  double polydispersity = 0.1;  ///< diameters uniform in d (1 +- this)
  double spacing = 0.92;        ///< centre spacing / diameter of the hexagonal packing (< 1:
                                ///< neighbours overlap, so each phase is connected in 2D)
  double jitter = 0.08;         ///< centre jitter as a fraction of the spacing
  double heavy_grey = 200.0, heavy_grey_sd = 30.0;  ///< disc greys (8-bit units)
  double light_grey = 50.0, light_grey_sd = 20.0;
  double heavy_gap_grey = 110.0;  ///< interstices between heavy discs
  double light_gap_grey = 25.0;
  double wall_grey = 8.0;
  double noise_sd = 6.0;              ///< Gaussian pixel noise (8-bit units)
  double highlights_per_mpx = 300.0;  ///< saturated spots per 10^6 px, anywhere in the box
  int highlight_radius_px = 1;
  HeavyPhase heavy = HeavyPhase::kBright;  ///< kDark: disc greys g -> 255 - g (interstices,
                                           ///< walls and highlights keep their shades)
  bool overhang = false;                   ///< mushroom cap on the deepest heavy finger
  int bit_depth = 8;  ///< 8 or 16 (16-bit: greys * 257 plus the noise at full resolution)
  std::uint64_t seed = 1;
  /// How messages name the settings (the CLI passes its flags, e.g. "--fluct-mm"). Messages give
  /// values in the options' own units (m, s, px), so a caller naming an option in other units
  /// (mm) checks that one itself first, as the CLI does.
  struct Names {
    std::string width_px = "width_px", height_px = "height_px", px_per_m = "px_per_m";
    std::string wall_px = "wall_px", z0 = "z0_m", modes = "modes", frames = "frames";
    std::string fps = "fps", fluct_rms = "fluct_rms_m", fluct_tau = "fluct_tau_s";
    std::string fluct_modes = "fluct_modes", bit_depth = "bit_depth";
  } names{};
};

/// Throws InputError naming the option (by `names`) when inconsistent.
void validate(const SynthOptions& options);

double box_width_m(const SynthOptions& o);    ///< L = (width_px - 2 wall_px) / px_per_m
double mean_height_m(const SynthOptions& o);  ///< z0 (mid-height when z0_m < 0)
Roi interior_roi(const SynthOptions& o);      ///< {wall_px, 0, width_px - 2 wall_px, height_px}
double frame_time_s(const SynthOptions& o, std::size_t frame);  ///< frame / fps

/// The fluctuation coefficients xi_j (j = 1..J) at a frame (empty when fluct_rms_m is 0).
std::vector<double> fluctuation_m(const SynthOptions& o, std::size_t frame);

/// The smooth model z(x, t) (no cap), x from the left wall; fluctuations of the frame nearest t.
double model_z_m(const SynthOptions& o, double x_m, double t_s);

/// The mushroom cap: an ellipse of heavy centred on the tip (x, z) of the deepest heavy finger
/// (lowest z over the analysed columns), half-width 0.4 D and half-height 0.12 D with
/// D = z0 - z_tip (absent when overhang is off or D <= 0). Where the cap reaches out beyond the
/// finger, a column crosses heavy -> light -> heavy (cap) -> light.
struct SynthCap {
  bool present = false;
  double x_m = 0.0, z_m = 0.0, half_width_m = 0.0, half_height_m = 0.0;
};
SynthCap overhang_cap(const SynthOptions& o, double t_s);

/// True where the model puts heavy particles: above z(x, t) or inside the cap.
bool is_heavy_at(const SynthOptions& o, const SynthCap& cap, double x_m, double z_m, double t_s);

/// Ground truth at the column centres an extraction with this wall exclusion analyses (ROI =
/// interior_roi): x from the left wall; z_m the first heavy -> light crossing scanning down;
/// z_deepest_m the lower edge of the heavy region connected to the top; overhang where they
/// differ. Heights clamped to [0, height].
struct SynthTruth {
  std::vector<double> x_m, z_m, z_deepest_m;
  std::vector<std::uint8_t> overhang;
};
SynthTruth truth_columns(const SynthOptions& o, std::size_t frame, int wall_exclusion_px = 10);

/// Renders one frame: CV_8UC1 (bit_depth 8) or CV_16UC1 (bit_depth 16).
cv::Mat render_frame(const SynthOptions& o, std::size_t frame);

struct SynthWriteOptions {
  std::string format = "png";  ///< png, tiff, jpg or bmp (16-bit: png or tiff)
  bool force = false;          ///< allow a non-empty folder (our frame_* and truth.json go first)
  unsigned threads = 0;        ///< 0: default_threads() (core/parallel.hpp)
  std::string command_line;    ///< recorded in truth.json
  /// How messages name the settings (the CLI passes its flags, e.g. "--out").
  struct Names {
    std::string out = "output folder", force = "force", format = "format", bit_depth = "bit_depth";
    std::string threads = "threads";
  } names{};
};

/// Frame file name: frame_0000.png, ... (at least 4 digits, more when frames > 10000).
std::string frame_file_name(const SynthOptions& o, std::size_t frame, const std::string& format);

/// The truth.json text (format in docs/imaging.md): geometry, modes with k, rates, onsets, and
/// the frame list with times.
std::string truth_json(const SynthOptions& o, const SynthWriteOptions& w);

/// Writes all frames and truth.json into `folder` (created if missing; its parent must exist),
/// rendering frames in parallel on `w.threads` workers (refused, InputError, when the frames in
/// flight would not fit the memory limit).
/// Refuses a non-empty folder without force (InputError naming `w.names.out`). Each file is written
/// to a temporary name and renamed. `progress` may be null.
void write_synth_frames(const SynthOptions& o,
                        const std::filesystem::path& folder,
                        const SynthWriteOptions& w,
                        Progress* progress);

}  // namespace fingering::imaging

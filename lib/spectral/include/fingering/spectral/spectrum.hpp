#pragma once
// Amplitude spectra of an interface z(x) (paper Eq. 7).
//
// Which amplitude: `amplitude_m` is the cosine amplitude of each mode, i.e. z(x) = mean +
// sum_m amplitude_m[m] cos(2 pi k_m x + phase_m), so a pure mode of height a gives a (this is
// 2|Z_m|/N for the unnormalised DFT of Eq. 7). `raw_abs_m` is |Z_m| of Eq. 7 itself (it grows with
// the number of samples N). Growth rates do not depend on the choice; amplitudes and the
// A < 0.4 lambda fit window do (paper-notes).
//
// Which modes (the leakage trap of paper-notes): the physical box imposes modes k_m = m / L_box
// with L_box the wall-to-wall width, but the analysed samples exclude the columns next to the
// side walls. A DFT of the cropped window puts the box modes between its bins, and the leakage of
// the fastest-growing mode makes every bin appear to grow at n(k_c). The default basis therefore
// keeps the box modes and finds their amplitudes by linear least squares on the samples actually
// analysed. Which box modes depends on the x boundary:
//  * Basis::kWallModes (side walls, the default): the walls impose dz/dx = 0 at x = 0 and x = L, so
//    the modes are cos(m pi x / L), m = 1, 2, ..., with k_m = m / (2 L) (cycles per length). Odd m
//    have no period that fits the box; the box basis below contains only the even ones, and an odd
//    wall mode leaks into every box mode (docs/theory.md, "Mode basis").
//  * Basis::kBoxModes (periodic x, e.g. a DEM box periodic in x): cos and sin of 2 pi m x / L,
//    k_m = m / L. Where the samples cover the whole box evenly this is exactly the DFT, and FFTW
//    computes it.
// Both find the amplitudes by linear least squares on the samples actually analysed.
// Basis::kWindowFft is the plain DFT of the analysed window (k_m = m / L_window), optionally with a
// Hann window, for comparison with scripts that do that.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace fingering::spectral {

enum class Basis { kWallModes, kBoxModes, kWindowFft };
const char* to_string(Basis b);  ///< "wall", "box", "fft"
enum class Window { kNone, kHann };

struct SpectrumOptions {
  Basis basis = Basis::kWallModes;
  Window window = Window::kNone;  ///< WindowFft only; amplitudes corrected by the coherent gain
  /// Highest mode number m reported; 0 = automatic: for BoxModes the largest M <= min(100,
  /// (N-1)/4) (WallModes: M <= min(200, (N-1)/2), the same highest k) whose least-squares problem
  /// has a condition number <= max_condition (with columns cut at the walls, high modes can combine
  /// into a function that lives in the cut columns only; its amplitude is undetermined and noise
  /// projected onto it shows in every mode); N/2 for WindowFft.
  int max_mode = 0;
  double max_condition = 5.0;
  std::string max_mode_name = "max_mode";  ///< how messages name max_mode (the CLI: "--max-mode")
};

/// One spectrum: modes m = 1..M (the mean is removed and reported separately).
struct Spectrum {
  std::vector<double> k_per_m;      ///< cycles per metre, k_m = m / L (wall modes: m / (2 L))
  std::vector<double> amplitude_m;  ///< cosine amplitude of mode m (>= 0), m
  std::vector<double> raw_abs_m;    ///< |Z_m| of Eq. 7 (N/2 * amplitude for BoxModes), m
  /// The mode's signed components (c, s), amplitude = hypot(c, s): the coefficients of the cosine
  /// and the sine (box modes, the FFT's real and minus imaginary part), (c, 0) for wall modes.
  /// A mode whose shape and phase do not change has constant components while its amplitude
  /// does: their mean over time separates a frozen perturbation from incoherent noise
  /// (lib/growth, the onset's coherent plateau).
  std::vector<double> cos_m, sin_m;
  double mean_m = 0.0;  ///< removed mean height, m
};

/// Computes spectra of many profiles sampled at the same positions. Construct once (the FFTW plan
/// or the least-squares projector is made here), then call analyse() from any number of threads.
class SpectrumAnalyzer {
 public:
  /// x_m: sample positions in box coordinates (0 = left wall), strictly increasing, inside
  /// [0, box_width_m]. Throws InputError if fewer than 8 samples or positions are invalid.
  SpectrumAnalyzer(std::vector<double> x_m, double box_width_m, SpectrumOptions options = {});
  ~SpectrumAnalyzer();
  SpectrumAnalyzer(SpectrumAnalyzer&&) noexcept;
  SpectrumAnalyzer& operator=(SpectrumAnalyzer&&) noexcept;

  /// z_m.size() must equal the number of positions. Thread-safe.
  Spectrum analyse(std::span<const double> z_m) const;

  const std::vector<double>& k_per_m() const;
  int max_mode() const;
  /// Condition number of the box-mode least-squares problem (1 for the FFT paths).
  double condition_number() const;
  /// "box-modes least squares (M modes, N samples)" or "FFT of the analysed window"; for files.
  std::string description() const;
  /// Length the wavenumbers refer to (box width, or the analysed window for WindowFft), m.
  double reference_length_m() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fingering::spectral

#include "fingering/spectral/spectrum.hpp"

#include <fftw3.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <mutex>
#include <numbers>

#include "fingering/core/error.hpp"

namespace fingering::spectral {
namespace {

// FFTW's planner is not thread-safe (fftw3 manual, "Thread safety"); plan creation and
// destruction are serialised here. Executing a plan on new arrays is thread-safe.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
template <typename T>
using FftwBuffer = std::unique_ptr<T[], FftwFree>;

template <typename T>
FftwBuffer<T> fftw_buffer(std::size_t n) {
  return FftwBuffer<T>(static_cast<T*>(fftw_malloc(sizeof(T) * std::max<std::size_t>(n, 1))));
}

// True when the samples are the N cell centres (or N left edges) of an even grid over the box:
// then the box modes are exactly the DFT bins and FFTW gives the least-squares answer directly.
Eigen::MatrixXd box_design(const std::vector<double>& x, double width, int modes) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(x.size()), 2 * modes + 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    design(r, 0) = 1.0;
    for (int m = 1; m <= modes; ++m) {
      const double phase = 2.0 * std::numbers::pi * m * x[i] / width;
      design(r, 2 * m - 1) = std::cos(phase);
      design(r, 2 * m) = std::sin(phase);
    }
  }
  return design;
}

// Side-wall modes: cos(m pi x / L), m = 1..M, plus the mean (dz/dx = 0 at both walls).
Eigen::MatrixXd wall_design(const std::vector<double>& x, double width, int modes) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(x.size()), modes + 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    design(r, 0) = 1.0;
    for (int m = 1; m <= modes; ++m) design(r, m) = std::cos(std::numbers::pi * m * x[i] / width);
  }
  return design;
}

double condition(const Eigen::MatrixXd& design) {
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(design);
  const auto& sv = svd.singularValues();
  return sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1)
                               : std::numeric_limits<double>::infinity();
}

bool covers_box_evenly(const std::vector<double>& x, double width) {
  const auto n = static_cast<double>(x.size());
  const double dx = width / n;
  const double offset = x.front();
  if (std::abs(offset - 0.5 * dx) > 1e-6 * dx && std::abs(offset) > 1e-6 * dx) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs(x[i] - (offset + static_cast<double>(i) * dx)) > 1e-6 * dx) return false;
  }
  return true;
}

}  // namespace

const char* to_string(Basis b) {
  switch (b) {
    case Basis::kWallModes:
      return "wall";
    case Basis::kBoxModes:
      return "box";
    case Basis::kWindowFft:
      return "fft";
  }
  return "?";
}

struct SpectrumAnalyzer::Impl {
  std::vector<double> x;
  double box_width = 0;
  double reference_length = 0;
  SpectrumOptions options;
  bool use_fft = false;
  int modes = 0;
  double cond = 1.0;
  std::vector<double> k;
  // FFT path
  fftw_plan plan = nullptr;
  std::vector<double> window;  // empty = none
  double coherent_gain = 1.0;
  // least-squares path: coefficients = projector * z; rows 0 = mean, 2m-1 = cos m, 2m = sin m
  // (wall modes: row m = cos(m pi x / L))
  Eigen::MatrixXd projector;

  ~Impl() {
    if (plan) {
      std::lock_guard lock(planner_mutex());
      fftw_destroy_plan(plan);
    }
  }
};

SpectrumAnalyzer::SpectrumAnalyzer(std::vector<double> x_m,
                                   double box_width_m,
                                   SpectrumOptions options)
    : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  const std::size_t n = x_m.size();
  if (n < 8) {
    throw InputError(
        "spectrum: need at least 8 interface samples across the bed, got " + std::to_string(n) +
        " (the analysed region is too narrow: widen it, or leave out fewer columns at the walls)");
  }
  if (!(box_width_m > 0) || !std::isfinite(box_width_m)) {
    throw InputError("spectrum: box width must be positive");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x_m[i]) || x_m[i] < -1e-12 * box_width_m ||
        x_m[i] > box_width_m * (1 + 1e-12) || (i > 0 && !(x_m[i] > x_m[i - 1]))) {
      throw InputError("spectrum: sample positions must increase strictly inside the box");
    }
  }
  s.x = std::move(x_m);
  s.box_width = box_width_m;
  s.options = options;
  const int n_int = static_cast<int>(n);

  if (options.basis == Basis::kWindowFft) {
    s.use_fft = true;
    // The window's length is N samples at the mean spacing.
    s.reference_length =
        (s.x.back() - s.x.front()) * static_cast<double>(n) / static_cast<double>(n - 1);
    s.modes = options.max_mode > 0 ? std::min(options.max_mode, n_int / 2) : n_int / 2;
    if (options.window == Window::kHann) {
      s.window.resize(n);
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) {
        s.window[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                            static_cast<double>(n - 1)));
        sum += s.window[i];
      }
      s.coherent_gain = sum / static_cast<double>(n);
    }
  } else {
    s.reference_length = box_width_m;
    const bool wall = options.basis == Basis::kWallModes;
    // The same highest wavenumber for both bases: wall mode 2M is box mode M.
    const int ceiling = wall ? std::max(1, std::min(200, (n_int - 1) / 2))
                             : std::max(1, std::min(100, (n_int - 1) / 4));
    const int per_mode = wall ? 1 : 2;
    auto design_for = [&](int modes) {
      return wall ? wall_design(s.x, box_width_m, modes) : box_design(s.x, box_width_m, modes);
    };
    s.use_fft = !wall && covers_box_evenly(s.x, box_width_m);
    s.modes = options.max_mode > 0 ? options.max_mode : ceiling;
    if (s.use_fft) {
      s.modes = std::min(s.modes, n_int / 2);
    } else if (options.max_mode == 0) {
      // The condition number grows with M; bisect for the largest acceptable M.
      int lo = 1, hi = ceiling;
      if (condition(design_for(hi)) > options.max_condition) {
        while (hi - lo > 1) {
          const int mid = (lo + hi) / 2;
          (condition(design_for(mid)) <= options.max_condition ? lo : hi) = mid;
        }
        s.modes = lo;
      }
    } else if (per_mode * s.modes + 1 > n_int) {
      throw InputError("spectrum: " + options.max_mode_name + " " + std::to_string(s.modes) +
                       " needs at least " + std::to_string(per_mode * s.modes + 1) +
                       " samples, have " + std::to_string(n));
    }
  }
  s.k.resize(static_cast<std::size_t>(s.modes));
  const double per_length = options.basis == Basis::kWallModes ? 1.0 / (2.0 * s.reference_length)
                                                               : 1.0 / s.reference_length;
  for (int m = 1; m <= s.modes; ++m) s.k[static_cast<std::size_t>(m - 1)] = m * per_length;

  if (s.use_fft) {
    auto in = fftw_buffer<double>(n);
    auto out = fftw_buffer<fftw_complex>(n / 2 + 1);
    std::lock_guard lock(planner_mutex());
    s.plan = fftw_plan_dft_r2c_1d(n_int, in.get(), out.get(), FFTW_ESTIMATE);
    FINGERING_ASSERT(s.plan != nullptr, "fftw_plan_dft_r2c_1d");
  } else {
    // Design matrix of the box modes at the analysed positions; its pseudo-inverse (via a
    // Householder QR, well conditioned for M <= (N-1)/4 and a few cropped columns) maps a
    // profile to the mode coefficients with one matrix-vector product per frame.
    const bool wall = options.basis == Basis::kWallModes;
    const Eigen::Index cols = (wall ? 1 : 2) * s.modes + 1;
    const Eigen::MatrixXd design =
        wall ? wall_design(s.x, box_width_m, s.modes) : box_design(s.x, box_width_m, s.modes);
    s.cond = condition(design);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
    if (qr.rank() < cols) {
      throw InputError("spectrum: the analysed samples cannot resolve " + std::to_string(s.modes) +
                       " modes; lower " + options.max_mode_name);
    }
    s.projector = qr.solve(
        Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)));
  }
}

SpectrumAnalyzer::~SpectrumAnalyzer() = default;
SpectrumAnalyzer::SpectrumAnalyzer(SpectrumAnalyzer&&) noexcept = default;
SpectrumAnalyzer& SpectrumAnalyzer::operator=(SpectrumAnalyzer&&) noexcept = default;

const std::vector<double>& SpectrumAnalyzer::k_per_m() const { return impl_->k; }
int SpectrumAnalyzer::max_mode() const { return impl_->modes; }
double SpectrumAnalyzer::condition_number() const { return impl_->cond; }
double SpectrumAnalyzer::reference_length_m() const { return impl_->reference_length; }

std::string SpectrumAnalyzer::description() const {
  const auto& s = *impl_;
  const std::string n = std::to_string(s.x.size());
  if (s.options.basis == Basis::kWindowFft) {
    return std::string("FFT of the analysed window (") + n + " samples" +
           (s.window.empty() ? "" : ", Hann window") + ")";
  }
  if (s.options.basis == Basis::kWallModes) {
    return "wall modes cos(m pi x / L_box), k = m / (2 L_box), by least squares on " + n +
           " samples (condition " + std::to_string(s.cond).substr(0, 4) + "), " +
           std::to_string(s.modes) + " modes";
  }
  return "box modes k = m / L_box" +
         std::string(s.use_fft ? " by FFT (samples cover the box evenly, " + n + " samples)"
                               : " by least squares on " + n + " cropped samples (condition " +
                                     std::to_string(s.cond).substr(0, 4) + ")") +
         ", " + std::to_string(s.modes) + " modes";
}

Spectrum SpectrumAnalyzer::analyse(std::span<const double> z_m) const {
  const auto& s = *impl_;
  const std::size_t n = s.x.size();
  FINGERING_ASSERT(z_m.size() == n, "profile length must match the sample positions");
  Spectrum out;
  out.k_per_m = s.k;
  out.amplitude_m.resize(static_cast<std::size_t>(s.modes));
  out.raw_abs_m.resize(static_cast<std::size_t>(s.modes));
  out.cos_m.assign(static_cast<std::size_t>(s.modes), 0.0);
  out.sin_m.assign(static_cast<std::size_t>(s.modes), 0.0);
  const double nd = static_cast<double>(n);

  if (s.use_fft) {
    double mean = 0;
    for (double z : z_m) mean += z;
    mean /= nd;
    out.mean_m = mean;
    auto in = fftw_buffer<double>(n);
    auto spec = fftw_buffer<fftw_complex>(n / 2 + 1);
    for (std::size_t i = 0; i < n; ++i) {
      in[i] = (z_m[i] - mean) * (s.window.empty() ? 1.0 : s.window[i]);
    }
    fftw_execute_dft_r2c(s.plan, in.get(), spec.get());
    for (int m = 1; m <= s.modes; ++m) {
      const auto mi = static_cast<std::size_t>(m);
      const double abs = std::hypot(spec[mi][0], spec[mi][1]) / s.coherent_gain;
      // The Nyquist bin (m = N/2, even N) has no conjugate partner: its cosine amplitude is |Z|/N.
      const double factor = (2 * m == static_cast<int>(n)) ? 1.0 : 2.0;
      out.raw_abs_m[mi - 1] = abs;
      out.amplitude_m[mi - 1] = factor * abs / nd;
      out.cos_m[mi - 1] = factor * spec[mi][0] / s.coherent_gain / nd;
      out.sin_m[mi - 1] = -factor * spec[mi][1] / s.coherent_gain / nd;
    }
    return out;
  }

  const Eigen::Map<const Eigen::VectorXd> z(z_m.data(), static_cast<Eigen::Index>(n));
  const Eigen::VectorXd c = s.projector * z;
  out.mean_m = c(0);
  if (s.options.basis == Basis::kWallModes) {
    for (int m = 1; m <= s.modes; ++m) {
      const double a = std::abs(c(m));
      out.amplitude_m[static_cast<std::size_t>(m - 1)] = a;
      out.raw_abs_m[static_cast<std::size_t>(m - 1)] = 0.5 * nd * a;
      out.cos_m[static_cast<std::size_t>(m - 1)] = c(m);
    }
    return out;
  }
  for (int m = 1; m <= s.modes; ++m) {
    const double a = std::hypot(c(2 * m - 1), c(2 * m));
    out.amplitude_m[static_cast<std::size_t>(m - 1)] = a;
    out.cos_m[static_cast<std::size_t>(m - 1)] = c(2 * m - 1);
    out.sin_m[static_cast<std::size_t>(m - 1)] = c(2 * m);
    out.raw_abs_m[static_cast<std::size_t>(m - 1)] = 0.5 * nd * a;
  }
  return out;
}

}  // namespace fingering::spectral

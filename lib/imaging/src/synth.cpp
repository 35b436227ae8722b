// The synthetic interface model and its ground truth (rendering: synth_render.cpp).
#include "fingering/imaging/synth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"
#include "synth_model.hpp"

namespace fingering::imaging {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

namespace detail {

bool cap_span(const SynthCap& cap, double x_m, double& bottom_m, double& top_m) {
  if (!cap.present) return false;
  const double u = (x_m - cap.x_m) / cap.half_width_m;
  if (u * u >= 1.0) return false;
  const double half = cap.half_height_m * std::sqrt(1.0 - u * u);
  bottom_m = cap.z_m - half;
  top_m = cap.z_m + half;
  return true;
}

}  // namespace detail

double SynthMode::amplitude_m(double t_s) const {
  const double e = a0_m * std::exp(n_per_s * t_s);
  return std::sqrt(plateau_m * plateau_m + e * e);
}

double SynthMode::onset_s() const { return std::log(plateau_m / a0_m) / n_per_s; }

double paper_like_rate(double m, double n_c, double m_c) {
  // Eq. (10) with B = n_c/K_c^2, G = 2 n_c^2/K_c, in units x = K/K_c = m/m_c:
  // (n/n_c)^2 + x^2 (n/n_c) - 2x = 0, positive root.
  const double x = m / m_c;
  return n_c * (-0.5 * x * x + std::sqrt(0.25 * x * x * x * x + 2.0 * x));
}

std::vector<SynthMode> paper_like_modes(std::uint64_t seed,
                                        double n_c,
                                        double m_c,
                                        double onset_c_s,
                                        double plateau_m,
                                        ModeBasis basis) {
  // One A0 for every mode (a white initial perturbation): faster modes reach their plateau
  // crossing earlier, so the onset order follows n(k).
  const double a0 = plateau_m * std::exp(-n_c * onset_c_s);
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  const bool wall = basis == ModeBasis::kWall;
  // Wall mode w(2m) has the k of box mode m; w3 (k = 1.5 / L) is the wall bed's own.
  const std::vector<double> numbers = wall ? std::vector<double>{3.0, 4.0, 6.0, 8.0, 10.0, 12.0}
                                           : std::vector<double>{2.0, 3.0, 4.0, 5.0, 6.0};
  std::vector<SynthMode> modes;
  for (double m : numbers) {
    SynthMode mode;
    mode.m = m;
    mode.wall = wall;
    mode.n_per_s = paper_like_rate(wall ? 0.5 * m : m, n_c, m_c);
    mode.a0_m = a0;
    mode.plateau_m = plateau_m;
    mode.phase_rad = phase(rng);
    modes.push_back(mode);
  }
  return modes;
}

std::string modes_basis_name(const std::vector<SynthMode>& modes) {
  const auto walls =
      std::count_if(modes.begin(), modes.end(), [](const SynthMode& m) { return m.wall; });
  if (walls == static_cast<long>(modes.size())) return "wall";
  return walls == 0 ? "box" : "mixed";
}

std::vector<SynthMode> parse_modes(const std::string& text,
                                   std::uint64_t seed,
                                   const std::string& what_flag) {
  std::vector<SynthMode> modes;
  std::mt19937_64 rng(seed ^ 0x51ed270b27f3a9c5ull);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * units::kPi);
  std::size_t start = 0;
  std::size_t index = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string entry =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    ++index;
    const std::string what = what_flag + " entry " + std::to_string(index);
    std::vector<std::string> parts;
    std::size_t p = 0;
    while (true) {
      const std::size_t colon = entry.find(':', p);
      parts.push_back(entry.substr(p, colon == std::string::npos ? std::string::npos : colon - p));
      if (colon == std::string::npos) break;
      p = colon + 1;
    }
    if (parts.size() != 4 && parts.size() != 5) {
      throw InputError(what + ": expected m:n:A0_mm:plateau_mm[:phase_rad], got '" + entry + "'");
    }
    SynthMode m;
    // "w5": side-wall mode cos(5 pi x / L), k = 5 / (2L).
    std::string mtext = parts[0];
    if (!mtext.empty() && (mtext[0] == 'w' || mtext[0] == 'W')) {
      m.wall = true;
      mtext = mtext.substr(1);
    }
    m.m = parse_double(mtext, what + " (m)");
    m.n_per_s = parse_double(parts[1], what + " (n)");
    m.a0_m = units::mm_to_m(parse_double(parts[2], what + " (A0_mm)"));
    m.plateau_m = units::mm_to_m(parse_double(parts[3], what + " (plateau_mm)"));
    const double drawn = phase(rng);  // drawn always, so later entries do not depend on this one
    m.phase_rad = parts.size() == 5 ? parse_double(parts[4], what + " (phase_rad)") : drawn;
    modes.push_back(m);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return modes;
}

void validate(const SynthOptions& o) {
  const SynthOptions::Names& n = o.names;
  if (o.width_px < 16 || o.width_px > 20000) {
    throw InputError(n.width_px + ": expected 16..20000, got " + std::to_string(o.width_px));
  }
  if (o.height_px < 16 || o.height_px > 20000) {
    throw InputError(n.height_px + ": expected 16..20000, got " + std::to_string(o.height_px));
  }
  if (!(o.px_per_m > 0.0) || !std::isfinite(o.px_per_m)) {
    throw InputError(n.px_per_m + ": expected a positive number of pixels per length");
  }
  if (o.wall_px < 0 || o.width_px - 2 * o.wall_px < 8) {
    throw InputError(n.wall_px + " " + std::to_string(o.wall_px) +
                     ": leaves fewer than 8 px of box");
  }
  if (o.frames < 1 || o.frames > 1000000) {
    throw InputError(n.frames + ": expected 1..1000000, got " + std::to_string(o.frames));
  }
  if (!(o.fps > 0.0) || !std::isfinite(o.fps)) {
    throw InputError(n.fps + ": expected a positive number, got " + number_text(o.fps));
  }
  if (o.bit_depth != 8 && o.bit_depth != 16) {
    throw InputError(n.bit_depth + ": expected 8 or 16, got " + std::to_string(o.bit_depth));
  }
  const double d_min = std::min(o.d_heavy_m, o.d_light_m) * o.px_per_m;
  if (!(o.d_heavy_m > 0.0) || !(o.d_light_m > 0.0) || d_min < 1.0) {
    throw InputError("particle diameters must be at least 1 px (got " +
                     number_text(o.d_heavy_m * o.px_per_m) + " and " +
                     number_text(o.d_light_m * o.px_per_m) + " px)");
  }
  if (std::max(o.d_heavy_m, o.d_light_m) * o.px_per_m > 0.25 * o.height_px) {
    throw InputError("particle diameters must be below a quarter of " + n.height_px);
  }
  if (!(o.spacing > 0.3 && o.spacing <= 2.0) || !(o.jitter >= 0.0 && o.jitter <= 0.5) ||
      !(o.polydispersity >= 0.0 && o.polydispersity < 0.5)) {
    throw InputError(
        "packing: expected 0.3 < spacing <= 2, 0 <= jitter <= 0.5, "
        "0 <= polydispersity < 0.5");
  }
  if (!(o.noise_sd >= 0.0) || !(o.highlights_per_mpx >= 0.0) || o.highlight_radius_px < 0) {
    throw InputError("noise and highlights must be >= 0");
  }
  if (!(o.fluct_rms_m >= 0.0) || !std::isfinite(o.fluct_rms_m)) {
    throw InputError(n.fluct_rms + ": expected an rms >= 0");
  }
  if (!(o.fluct_tau_s >= 0.0) || !std::isfinite(o.fluct_tau_s)) {
    throw InputError(n.fluct_tau + ": expected a correlation time >= 0 s");
  }
  if (o.fluct_modes < 1 || o.fluct_modes > 10000) {
    throw InputError(n.fluct_modes + ": expected 1..10000, got " + std::to_string(o.fluct_modes));
  }
  if (o.modes.empty()) throw InputError(n.modes + ": expected at least one mode");
  for (std::size_t i = 0; i < o.modes.size(); ++i) {
    const SynthMode& m = o.modes[i];
    const std::string where = n.modes + " entry " + std::to_string(i + 1);
    if (!(m.m > 0.0) || !std::isfinite(m.m)) {
      throw InputError(where + ": mode number must be > 0, got " + number_text(m.m));
    }
    if (!std::isfinite(m.n_per_s)) throw InputError(where + ": growth rate must be finite");
    if (!(m.a0_m > 0.0) || !std::isfinite(m.a0_m)) {
      throw InputError(where + ": A0 must be > 0, got " + number_text(m.a0_m) + " m");
    }
    if (!(m.plateau_m > 0.0) || !std::isfinite(m.plateau_m)) {
      throw InputError(where + ": plateau must be > 0, got " + number_text(m.plateau_m) + " m");
    }
    if (!std::isfinite(m.phase_rad)) throw InputError(where + ": phase must be finite");
  }
  if (o.z0_m >= 0.0 && o.z0_m * o.px_per_m > o.height_px) {
    throw InputError(n.z0 + ": the mean interface height lies above the frame");
  }
}

double box_width_m(const SynthOptions& o) { return (o.width_px - 2 * o.wall_px) / o.px_per_m; }

double mean_height_m(const SynthOptions& o) {
  return o.z0_m >= 0.0 ? o.z0_m : 0.5 * o.height_px / o.px_per_m;
}

Roi interior_roi(const SynthOptions& o) {
  return {o.wall_px, 0, o.width_px - 2 * o.wall_px, o.height_px};
}

double frame_time_s(const SynthOptions& o, std::size_t frame) {
  return static_cast<double>(frame) / o.fps;
}

std::vector<double> fluctuation_m(const SynthOptions& o, std::size_t frame) {
  std::vector<double> xi;
  if (!(o.fluct_rms_m > 0.0) || o.fluct_modes < 1) return xi;
  // A stream of its own (not the per-frame pixel streams): the process is sequential in frames,
  // replayed from frame 0 (J x frames draws, negligible beside rendering).
  std::seed_seq seq{
      static_cast<std::uint32_t>(o.seed), static_cast<std::uint32_t>(o.seed >> 32), 0xf1c7u};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> g(0.0, 1.0);
  // A cosine of amplitude c has variance c^2 / 2 over x: split the variance over J modes.
  const double sd = o.fluct_rms_m * std::sqrt(2.0 / o.fluct_modes);
  const double rho = o.fluct_tau_s > 0.0 ? std::exp(-1.0 / (o.fps * o.fluct_tau_s)) : 0.0;
  const double innov = std::sqrt(1.0 - rho * rho);
  xi.resize(static_cast<std::size_t>(o.fluct_modes));
  for (double& v : xi) v = sd * g(rng);  // stationary start
  for (std::size_t f = 1; f <= frame; ++f) {
    for (double& v : xi) v = rho * v + innov * sd * g(rng);
  }
  return xi;
}

namespace {

std::size_t nearest_frame(const SynthOptions& o, double t_s) {
  return static_cast<std::size_t>(std::max(0L, std::lround(t_s * o.fps)));
}

}  // namespace

namespace detail {

std::vector<DisplacementTerm> displacement_terms(const SynthOptions& o,
                                                 double t_s,
                                                 const std::vector<double>& xi) {
  const double L = box_width_m(o);
  std::vector<DisplacementTerm> terms;
  terms.reserve(o.modes.size() + xi.size());
  for (const SynthMode& m : o.modes) {
    if (m.wall) {
      terms.push_back({m.amplitude_m(t_s) * (std::cos(m.phase_rad) < 0.0 ? -1.0 : 1.0),
                       std::numbers::pi * m.m / L,
                       0.0});
    } else {
      terms.push_back({m.amplitude_m(t_s), kTwoPi * m.m / L, m.phase_rad});
    }
  }
  for (std::size_t j = 0; j < xi.size(); ++j) {
    terms.push_back({xi[j], std::numbers::pi * static_cast<double>(j + 1) / L, 0.0});
  }
  return terms;
}

double advection_share(const std::vector<DisplacementTerm>& terms) {
  // sum |a| k bounds both |dD/dx| and |dD/dz| of D = sum a cos(kx + phase) exp(-k |z - z0|)
  // everywhere (each is largest at the interface, where the decays are 1).
  double strain = 0.0;
  for (const DisplacementTerm& d : terms) strain += std::abs(d.amplitude_m) * d.k_rad_per_m;
  return strain > kMaxTextureStrain ? kMaxTextureStrain / strain : 1.0;
}

double z_with(const SynthOptions& o, double x_m, double t_s, const std::vector<double>& xi) {
  double z = mean_height_m(o);
  for (const DisplacementTerm& d : displacement_terms(o, t_s, xi)) {
    z += d.amplitude_m * std::cos(d.k_rad_per_m * x_m + d.phase_rad);
  }
  return z;
}

SynthCap cap_with(const SynthOptions& o, double t_s, const std::vector<double>& xi) {
  SynthCap cap;
  if (!o.overhang) return cap;
  const int cols = o.width_px - 2 * o.wall_px;
  double best_z = 0.0;
  double best_x = 0.0;
  for (int c = 0; c < cols; ++c) {
    const double x = (c + 0.5) / o.px_per_m;
    const double z = z_with(o, x, t_s, xi);
    if (c == 0 || z < best_z) {
      best_z = z;
      best_x = x;
    }
  }
  const double depth = mean_height_m(o) - best_z;
  if (!(depth > 0.0)) return cap;
  cap.present = true;
  cap.x_m = best_x;
  cap.z_m = best_z;
  cap.half_width_m = 0.4 * depth;
  cap.half_height_m = 0.12 * depth;
  return cap;
}

}  // namespace detail

using detail::cap_span;
using detail::cap_with;
using detail::z_with;

double model_z_m(const SynthOptions& o, double x_m, double t_s) {
  return z_with(o, x_m, t_s, fluctuation_m(o, nearest_frame(o, t_s)));
}

SynthCap overhang_cap(const SynthOptions& o, double t_s) {
  return cap_with(o, t_s, fluctuation_m(o, nearest_frame(o, t_s)));
}

bool is_heavy_at(const SynthOptions& o, const SynthCap& cap, double x_m, double z_m, double t_s) {
  if (z_m > model_z_m(o, x_m, t_s)) return true;
  double bottom = 0.0;
  double top = 0.0;
  return cap_span(cap, x_m, bottom, top) && z_m >= bottom && z_m <= top;
}

SynthTruth truth_columns(const SynthOptions& o, std::size_t frame, int wall_exclusion_px) {
  const double t = frame_time_s(o, frame);
  const std::vector<double> xi = fluctuation_m(o, frame);
  const SynthCap cap = cap_with(o, t, xi);
  const int cols = o.width_px - 2 * o.wall_px;
  const double h_m = o.height_px / o.px_per_m;
  SynthTruth truth;
  for (int c = wall_exclusion_px; c < cols - wall_exclusion_px; ++c) {
    const double x = (c + 0.5) / o.px_per_m;
    double z = z_with(o, x, t, xi);
    double deepest = z;
    bool overhang = false;
    double bottom = 0.0;
    double top = 0.0;
    if (cap_span(cap, x, bottom, top)) {
      if (top >= z) {
        // The cap joins the heavy region above: one crossing, at the lower of the two.
        z = std::min(z, bottom);
        deepest = z;
      } else {
        deepest = bottom;  // heavy -> light -> heavy (cap) -> light
        overhang = true;
      }
    }
    truth.x_m.push_back(x);
    truth.z_m.push_back(std::clamp(z, 0.0, h_m));
    truth.z_deepest_m.push_back(std::clamp(deepest, 0.0, h_m));
    truth.overhang.push_back(overhang && deepest > 0.0 ? 1 : 0);
  }
  return truth;
}

}  // namespace fingering::imaging

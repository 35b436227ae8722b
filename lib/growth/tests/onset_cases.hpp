#pragma once
// Synthetic interfaces z(x, t) with a known onset and a known k_c, shared by the onset / k_c
// calibration tool (bench/calibration/onset_kc.cpp, docs/calibration.md "The onset") and its
// small ctest (onset_calibration_test.cpp).
//
// One interface: a 0.2 m bed sampled at 200 column centres, 5 cut at each wall; 150 frames at
// 25 fps. A band of three growing modes m_c - 1, m_c, m_c + 1 (m_c in 3..5; m_c is the fastest:
// n_c in 1.5-2.0 1/s, the neighbours 8-25 % slower), each on a plateau like `fingering synth`'s,
//   a(t) = sqrt(p^2 + (A0 e^{n t})^2),  onset t_on = ln(p / A0) / n in 1.5-2.5 s,
// with a fixed sign (wall basis: cos(m pi x / L)) or phase (box: cos(2 pi m x / L + phi)); the
// plateau p is 0.5-2 times the per-coefficient rms of the fluctuations. A nonlinear second
// harmonic of the k_c mode, a_2 = 0.1 (2 pi k_c) a_c^2 at 2 m_c (phase 2 phi), which grows at
// 2 n_c late in the linear regime. Noise: fluctuations in modes 1..20 with 0.3 mm rms in all,
// each coefficient white in time or AR(1) with correlation time tau, plus 0.25 mm white noise
// per column (the set-up of calibration_test.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "fingering/core/interface_history.hpp"

namespace fingering::growth::onset_cases {

struct TrueMode {
  int m = 0;  ///< mode number on the basis' own scale (k = m / (2L) wall, m / L box)
  double n = 0, onset_s = 0, plateau_m = 0;
};

struct Case {
  InterfaceHistory history;
  std::vector<TrueMode> growing;  ///< growing[1] is the k_c mode (m_c)
  int m_c = 0;
  bool wall = true;
};

/// The mode number of wavenumber k on the case's basis.
inline int mode_number(const Case& c, double k_per_m) {
  const double L = c.history.box_width_m;
  return static_cast<int>(std::lround(k_per_m * (c.wall ? 2 * L : L)));
}

/// `frozen_sd`: a detection error frozen in time (as rendered frames' grain lattice gives), a
/// coefficient of sd `frozen_sd` x the fluctuations' per-coefficient sd in every mode 1..40 (each
/// component), drawn once from a stream of its own (0: none, and the case is as before).
inline Case make_case(bool wall, double tau_s, std::uint64_t seed, double frozen_sd = 0.0) {
  constexpr double kPi = std::numbers::pi;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double L = 0.2, fps = 25.0, dt = 1.0 / fps;
  const std::size_t T = 150, cols = 200, cut = 5;
  const int fluct_modes = 20;
  const double fluct_rms = 3e-4, column_noise = 2.5e-4;
  const int per_mode = wall ? 1 : 2;
  const double coef_sd = fluct_rms * std::sqrt(2.0 / (fluct_modes * per_mode));

  Case c;
  c.wall = wall;
  InterfaceHistory& h = c.history;
  h.box_width_m = L;
  h.periodic_x = !wall;
  for (std::size_t i = cut; i < cols - cut; ++i) {
    h.x_m.push_back((static_cast<double>(i) + 0.5) * L / static_cast<double>(cols));
  }
  c.m_c = 3 + static_cast<int>(uni(rng) * 3.0);
  const double n_c = 1.5 + 0.5 * uni(rng);
  struct Growing {
    TrueMode truth;
    double a0 = 0, phase = 0, sign = 1;
  };
  std::vector<Growing> g;
  for (int d = -1; d <= 1; ++d) {
    Growing gm;
    gm.truth.m = c.m_c + d;
    gm.truth.n = d == 0 ? n_c : n_c * (1.0 - 0.08 - 0.17 * uni(rng));
    gm.truth.onset_s = 1.5 + uni(rng);
    gm.truth.plateau_m = coef_sd * (0.5 + 1.5 * uni(rng));
    gm.a0 = gm.truth.plateau_m * std::exp(-gm.truth.n * gm.truth.onset_s);
    gm.phase = 2 * kPi * uni(rng);
    gm.sign = uni(rng) < 0.5 ? -1.0 : 1.0;
    g.push_back(gm);
    c.growing.push_back(gm.truth);
  }
  const double k_c = wall ? c.m_c / (2 * L) : c.m_c / L;
  auto shape_of = [&](int m, double phase, double x) {
    return wall ? std::cos(kPi * m * x / L) : std::cos(2 * kPi * m * x / L + phase);
  };
  std::vector<std::vector<double>> shape, fluct;
  for (const auto& gm : g) {
    std::vector<double> v;
    for (double x : h.x_m) v.push_back(gm.sign * shape_of(gm.truth.m, gm.phase, x));
    shape.push_back(v);
  }
  std::vector<double> harmonic;
  for (double x : h.x_m) harmonic.push_back(shape_of(2 * c.m_c, 2 * g[1].phase, x));
  for (int j = 1; j <= fluct_modes; ++j) {
    for (int part = 0; part < per_mode; ++part) {
      std::vector<double> v;
      for (double x : h.x_m) {
        v.push_back(wall        ? std::cos(kPi * j * x / L)
                    : part == 0 ? std::cos(2 * kPi * j * x / L)
                                : std::sin(2 * kPi * j * x / L));
      }
      fluct.push_back(v);
    }
  }
  std::vector<double> frozen(h.x_m.size(), 0.0);
  if (frozen_sd > 0) {
    std::mt19937_64 frozen_rng(seed ^ 0x6a09e667f3bcc909ull);
    for (int j = 1; j <= 40; ++j) {
      for (int part = 0; part < per_mode; ++part) {
        const double f = frozen_sd * coef_sd * gauss(frozen_rng);
        for (std::size_t i = 0; i < h.x_m.size(); ++i) {
          const double x = h.x_m[i];
          frozen[i] += f * (wall        ? std::cos(kPi * j * x / L)
                            : part == 0 ? std::cos(2 * kPi * j * x / L)
                                        : std::sin(2 * kPi * j * x / L));
        }
      }
    }
  }
  const double rho = tau_s > 0 ? std::exp(-dt / tau_s) : 0.0;
  const double innov = std::sqrt(1.0 - rho * rho);
  std::vector<double> xi(static_cast<std::size_t>(fluct_modes * per_mode));
  for (auto& v : xi) v = coef_sd * gauss(rng);
  for (std::size_t t = 0; t < T; ++t) {
    const double time = dt * static_cast<double>(t);
    h.time_s.push_back(time);
    if (t > 0) {
      for (auto& v : xi) v = rho * v + innov * coef_sd * gauss(rng);
    }
    std::vector<double> amp(g.size());
    for (std::size_t k = 0; k < g.size(); ++k) {
      const double e = g[k].a0 * std::exp(g[k].truth.n * time);
      amp[k] = std::sqrt(g[k].truth.plateau_m * g[k].truth.plateau_m + e * e);
    }
    const double a2 = 0.1 * 2 * kPi * k_c * amp[1] * amp[1];
    for (std::size_t i = 0; i < h.x_m.size(); ++i) {
      double z = 0.06 + a2 * harmonic[i];
      for (std::size_t k = 0; k < g.size(); ++k) z += amp[k] * shape[k][i];
      for (std::size_t j = 0; j < xi.size(); ++j) z += xi[j] * fluct[j][i];
      h.z_m.push_back(z + frozen[i] + column_noise * gauss(rng));
    }
  }
  return c;
}

/// What the analysis' k_c is, against the truth.
enum class KcVerdict { kPeak, kNeighbour, kHarmonic, kArtefact, kNone };

inline KcVerdict kc_verdict(const Case& c, bool has_kc, double k_c_per_m) {
  if (!has_kc) return KcVerdict::kNone;
  const int m = mode_number(c, k_c_per_m);
  if (m == c.m_c) return KcVerdict::kPeak;
  if (std::abs(m - c.m_c) == 1) return KcVerdict::kNeighbour;
  for (const TrueMode& t : c.growing) {
    if (m == 2 * t.m || m == 3 * t.m) return KcVerdict::kHarmonic;
  }
  return KcVerdict::kArtefact;
}

inline const TrueMode* truth_of(const Case& c, double k_per_m) {
  const int m = mode_number(c, k_per_m);
  for (const TrueMode& t : c.growing) {
    if (t.m == m) return &t;
  }
  return nullptr;
}

}  // namespace fingering::growth::onset_cases

#pragma once
// Kernel formulas as inline templates on (kernel, kept dimensions D), so that the grid loops in
// accumulate.cpp are compiled once per combination with no dispatch in the inner loop.
// Formulas and conventions: fingering/coarsegrain/kernel.hpp and docs/coarse-graining.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "fingering/coarsegrain/kernel.hpp"

namespace fingering::coarsegrain::detail {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kExpMinusNineHalves = 0.011108996538242306;  // exp(-9/2)
inline constexpr int kQuadraturePoints = 10;

/// Everything a kernel evaluation needs, precomputed from (type, w).
struct ReducedTable;
struct LineTable;

struct KernelParams {
  double w = 0.0;        ///< width, m
  double R = 0.0;        ///< support radius, m
  double R2 = 0.0;       ///< R^2
  double norm = 0.0;     ///< psi_3 prefactor: 1/V, C or 105/(16 pi c^3)
  double inv_2w2 = 0.0;  ///< 1/(2 w^2) (Gaussian)
  /// Optional tables of psi_2 and of its line integrals for the kernels whose psi_2 is costly
  /// (Gaussian: erf; Lucy: log) and whose line integral needs quadrature; null: exact formulas.
  const ReducedTable* reduced2 = nullptr;
  const LineTable* line2 = nullptr;
};

KernelParams make_params(KernelType type, double w);

/// Gauss-Legendre nodes on [-1, 1] and weights, computed once (Newton on P_n).
struct GaussLegendre {
  std::array<double, kQuadraturePoints> x{};
  std::array<double, kQuadraturePoints> weight{};
};
const GaussLegendre& gauss_legendre();

/// psi_D(sqrt(rho2)) from the closed forms; zero outside the support (D > 0).
template <KernelType K, int D>
inline double reduced_exact(const KernelParams& k, double rho2) {
  if constexpr (D == 0) {
    (void)k;
    (void)rho2;
    return 1.0;
  } else {
    if (rho2 >= k.R2) return 0.0;
    if constexpr (K == KernelType::kHeaviside) {
      if constexpr (D == 3) return k.norm;
      if constexpr (D == 2) return 2.0 * k.norm * std::sqrt(k.R2 - rho2);
      if constexpr (D == 1) return kPi * k.norm * (k.R2 - rho2);
    } else if constexpr (K == KernelType::kGaussian) {
      const double g = std::exp(-rho2 * k.inv_2w2);
      if constexpr (D == 3) return k.norm * g;
      if constexpr (D == 2)
        return k.norm * std::sqrt(2.0 * kPi) * k.w * g *
               std::erf(std::sqrt(k.R2 - rho2) / (std::numbers::sqrt2 * k.w));
      if constexpr (D == 1) return 2.0 * kPi * k.w * k.w * k.norm * (g - kExpMinusNineHalves);
    } else {  // Lucy, c = R = w
      const double c = k.R;
      if constexpr (D == 3) {
        const double x = std::sqrt(rho2) / c;
        const double one_minus = 1.0 - x;
        return k.norm * (1.0 + 3.0 * x) * one_minus * one_minus * one_minus;
      }
      if constexpr (D == 2) {
        // 2 int_0^h psi(sqrt(rho^2 + y^2)) dy, h = sqrt(c^2 - rho^2), term by term in powers of
        // r^2 = rho^2 + y^2; the r^3 term uses
        // int (rho^2 + y^2)^{3/2} dy = y (2y^2 + 5 rho^2) r / 8 + 3 rho^4 / 8 ln(y + r).
        const double r2 = rho2;
        const double h2 = k.R2 - r2;
        const double h = std::sqrt(h2);
        const double i0 = h;
        const double i2 = r2 * h + h2 * h / 3.0;
        const double i4 = r2 * r2 * h + 2.0 * r2 * h2 * h / 3.0 + h2 * h2 * h / 5.0;
        double i3 = h * (2.0 * h2 + 5.0 * r2) * c / 8.0;
        if (r2 > 0.0) i3 += 3.0 * r2 * r2 / 8.0 * std::log((h + c) / std::sqrt(r2));
        const double c2 = c * c;
        return 2.0 * k.norm * (i0 - 6.0 * i2 / c2 + 8.0 * i3 / (c2 * c) - 3.0 * i4 / (c2 * c2));
      }
      if constexpr (D == 1) {
        const double a2 = rho2 / k.R2;
        const double a = std::sqrt(a2);
        const double a4 = a2 * a2;
        return 2.0 * kPi * k.R2 * k.norm *
               (0.1 - (0.5 * a2 - 1.5 * a4 + 1.6 * a4 * a - 0.5 * a4 * a2));
      }
    }
  }
}

/// Cubic (4-point Lagrange) interpolation on n equally spaced nodes over [0, 1]: O(step^4),
/// one-sided stencils at the ends.
inline void lagrange4(double f, int n, int& base, std::array<double, 4>& wgt) {
  const int i = static_cast<int>(f);
  base = std::clamp(i - 1, 0, n - 4);
  const double t = f - base;  // position among nodes base .. base + 3, in [0, 3]
  wgt[0] = -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0;
  wgt[1] = t * (t - 2.0) * (t - 3.0) / 2.0;
  wgt[2] = -t * (t - 1.0) * (t - 3.0) / 2.0;
  wgt[3] = t * (t - 1.0) * (t - 2.0) / 6.0;
}

/// psi_2 tabulated in a variable in which it is smooth up to both ends: for the Gaussian, the
/// erf factor in eta = sqrt(1 - rho^2 / R^2) (psi_2 = that times exp(-rho^2 / 2w^2)); for Lucy,
/// psi_2 itself in rho / R (its rho^4 ln rho term is smooth enough there, not in rho^2).
struct ReducedTable {
  static constexpr int kNodes = 1025;
  std::vector<double> value;
  double R = 0.0, R2 = 0.0;
  double inv_2w2 = 0.0;  ///< > 0: Gaussian
  double at(double rho2) const {
    const bool gaussian = inv_2w2 > 0.0;
    const double coord = gaussian ? std::sqrt(std::max(0.0, 1.0 - rho2 / R2)) : std::sqrt(rho2) / R;
    int base = 0;
    std::array<double, 4> wgt{};
    lagrange4(std::min(coord, 1.0) * (kNodes - 1), kNodes, base, wgt);
    const double* v = value.data() + base;
    const double t = wgt[0] * v[0] + wgt[1] * v[1] + wgt[2] * v[2] + wgt[3] * v[3];
    return gaussian ? t * std::exp(-rho2 * inv_2w2) : t;
  }
};

/// I(d2, u) = int_0^u psi_2(sqrt(d2 + t^2)) dt for |u| <= h = sqrt(R^2 - d2), odd in u,
/// tabulated in sigma = x / (1 + sqrt(1 - x^2)) = tan(theta / 2), x = u / h = sin(theta) (smooth
/// where the line meets the support) and, across lines, in eta = h / R for the Gaussian (with the
/// factor exp(-d2 / 2w^2) taken out, which is what varies fast) or in d / R for Lucy (whose
/// log term makes I non-smooth in d^2 as the line passes through the centre).
struct LineTable {
  static constexpr int kLines = 257;
  static constexpr int kSigma = 513;
  std::vector<double> value;  ///< kLines rows of kSigma
  double R = 0.0;
  double inv_2w2 = 0.0;  ///< > 0: Gaussian
  /// I(d2, ub) - I(d2, ua) for -h <= ua <= ub <= h.
  double diff(double d2, double h, double ua, double ub) const {
    const bool gaussian = inv_2w2 > 0.0;
    int bi = 0;
    std::array<double, 4> wi{};
    lagrange4(std::min(gaussian ? h / R : std::sqrt(d2) / R, 1.0) * (kLines - 1), kLines, bi, wi);
    const double v = at(bi, wi, h, ub) - at(bi, wi, h, ua);
    return gaussian ? v * std::exp(-d2 * inv_2w2) : v;
  }

 private:
  double at(int bi, const std::array<double, 4>& wi, double h, double u) const {
    const double x = std::clamp(u / h, -1.0, 1.0);
    const double ax = std::abs(x);
    const double sigma = ax / (1.0 + std::sqrt(std::max(0.0, 1.0 - ax * ax)));
    int bj = 0;
    std::array<double, 4> wj{};
    lagrange4(sigma * (kSigma - 1), kSigma, bj, wj);
    double sum = 0.0;
    for (int a = 0; a < 4; ++a) {
      const double* row = value.data() + static_cast<std::size_t>(bi + a) * kSigma + bj;
      sum += wi[static_cast<std::size_t>(a)] *
             (wj[0] * row[0] + wj[1] * row[1] + wj[2] * row[2] + wj[3] * row[3]);
    }
    return x < 0.0 ? -sum : sum;
  }
};

/// The tables for one kernel; attach_tables() fills them (Gaussian, Lucy) and points k at them.
/// `tables` must outlive every use of k.
struct KernelTables {
  ReducedTable reduced;
  LineTable line;
};
void attach_tables(KernelType type, KernelParams& k, KernelTables& tables);

/// psi_D, from the table where one is attached.
template <KernelType K, int D>
inline double reduced(const KernelParams& k, double rho2) {
  if constexpr (D == 2 && K != KernelType::kHeaviside) {
    if (k.reduced2 != nullptr) return rho2 >= k.R2 ? 0.0 : k.reduced2->at(rho2);
  }
  return reduced_exact<K, D>(k, rho2);
}

/// int_{ua}^{ub} f(u) du for -h <= ua < ub <= h, where f(u) = psi_D(sqrt(d2 + u^2)) and
/// h^2 = R^2 - d2 is where the segment leaves the support. The reduced kernels vanish there like
/// sqrt(h^2 - u^2) (Gaussian psi_2) or a power of it, which Gauss-Legendre handles badly; with
/// u = h sin(theta) the integrand f(h sin theta) h cos theta is smooth. The interval is split at
/// u = 0, the point nearest to the field point, where the integrand may have a kink as d2 -> 0.
template <class F>
inline double quadrature(F&& f, double ua, double ub, double h) {
  const GaussLegendre& gl = gauss_legendre();
  auto piece = [&](double a, double b) {
    const double half = 0.5 * (b - a);
    const double mid = 0.5 * (a + b);
    double sum = 0.0;
    for (std::size_t q = 0; q < gl.x.size(); ++q) {
      const double theta = mid + half * gl.x[q];
      sum += gl.weight[q] * f(h * std::sin(theta)) * h * std::cos(theta);
    }
    return half * sum;
  };
  const double ta = std::asin(std::clamp(ua / h, -1.0, 1.0));
  const double tb = std::asin(std::clamp(ub / h, -1.0, 1.0));
  if (ta < 0.0 && tb > 0.0) return piece(ta, 0.0) + piece(0.0, tb);
  return piece(ta, tb);
}

/// Odd antiderivative of the Lucy psi_1 polynomial in a = u/c, without the 105/8 prefactor.
inline double lucy_q(double u, double c) {
  const double a = std::abs(u) / c;
  const double a2 = a * a;
  const double a3 = a2 * a;
  const double v = 0.1 * a - a3 / 6.0 + 0.3 * a3 * a2 - (4.0 / 15.0) * a3 * a3 + a3 * a3 * a / 14.0;
  return u < 0.0 ? -v : v;
}

/// int_{ua}^{ub} psi_D(sqrt(d2 + u^2)) du, where [ua, ub] already lies inside the support:
/// d2 + u^2 <= R^2 (d2 = 0 for D = 1).
template <KernelType K, int D>
inline double line_integral(
    const KernelParams& k, double d2, double ua, double ub, bool short_segment) {
  if constexpr (D == 0) {
    (void)k;
    (void)d2;
    (void)short_segment;
    return ub - ua;
  } else if constexpr (K == KernelType::kHeaviside) {
    if constexpr (D == 3) return k.norm * (ub - ua);
    if constexpr (D == 2) {
      const double h2 = std::max(k.R2 - d2, 0.0);
      const double h = std::sqrt(h2);
      if (h <= 0.0) return 0.0;
      // F(u) = int_0^u sqrt(h^2 - t^2) dt; at a clipped end (u = -+h) no asin is needed.
      auto F = [&](double u) {
        if (u <= -h) return -0.25 * kPi * h2;
        if (u >= h) return 0.25 * kPi * h2;
        return 0.5 * (u * std::sqrt(std::max((h - u) * (h + u), 0.0)) + h2 * std::asin(u / h));
      };
      return 2.0 * k.norm * (F(ub) - F(ua));
    }
    if constexpr (D == 1) {
      const double h2 = k.R2 - d2;
      auto F = [&](double u) { return h2 * u - u * u * u / 3.0; };
      return kPi * k.norm * (F(ub) - F(ua));
    }
  } else if constexpr (K == KernelType::kGaussian) {
    const double s = 1.0 / (std::numbers::sqrt2 * k.w);
    const double erf_part = k.w * std::sqrt(kPi / 2.0) * (std::erf(ub * s) - std::erf(ua * s));
    if constexpr (D == 3) return k.norm * std::exp(-d2 * k.inv_2w2) * erf_part;
    if constexpr (D == 1)
      return 2.0 * kPi * k.w * k.w * k.norm *
             (std::exp(-d2 * k.inv_2w2) * erf_part - kExpMinusNineHalves * (ub - ua));
    if constexpr (D == 2) {
      const double h = std::sqrt(std::max(k.R2 - d2, 0.0));
      if (h <= 0.0) return 0.0;
      if (k.line2 != nullptr) {
        // The table's I(ub) - I(ua) has an absolute error (~1e-9 psi_2(0) R) that the division
        // by a short segment's length would magnify: short segments take the quadrature, on the
        // (tabulated) kernel.
        if (!short_segment) return k.line2->diff(d2, h, ua, ub);
        return quadrature([&](double u) { return reduced<K, 2>(k, d2 + u * u); }, ua, ub, h);
      }
      return quadrature([&](double u) { return reduced_exact<K, 2>(k, d2 + u * u); }, ua, ub, h);
    }
  } else {  // Lucy
    if constexpr (D == 1)
      return 2.0 * kPi * k.R2 * k.norm * k.R * (lucy_q(ub, k.R) - lucy_q(ua, k.R));
    if constexpr (D == 2) {
      const double h = std::sqrt(std::max(k.R2 - d2, 0.0));
      if (h <= 0.0) return 0.0;
      if (k.line2 != nullptr) {
        // The table's I(ub) - I(ua) has an absolute error (~1e-9 psi_2(0) R) that the division
        // by a short segment's length would magnify: short segments take the quadrature, on the
        // (tabulated) kernel.
        if (!short_segment) return k.line2->diff(d2, h, ua, ub);
        return quadrature([&](double u) { return reduced<K, 2>(k, d2 + u * u); }, ua, ub, h);
      }
      return quadrature([&](double u) { return reduced_exact<K, 2>(k, d2 + u * u); }, ua, ub, h);
    }
    if constexpr (D == 3) {
      // psi = A (1 - 6 r^2/c^2 + 8 r^3/c^3 - 3 r^4/c^4), r^2 = d2 + u^2, term by term; the r^3
      // term uses int (d2 + u^2)^{3/2} du = u (2u^2 + 5 d2) r / 8 + 3 d2^2 / 8 asinh(u / d).
      const double c = k.R, c2 = c * c;
      const double d = std::sqrt(d2);
      auto P = [&](double u) {
        const double u2 = u * u;
        const double r = std::sqrt(d2 + u2);
        double j3 = u * (2.0 * u2 + 5.0 * d2) * r / 8.0;
        if (d > 0.0) j3 += 3.0 * d2 * d2 / 8.0 * std::asinh(u / d);
        const double j2 = d2 * u + u2 * u / 3.0;
        const double j4 = d2 * d2 * u + 2.0 * d2 * u2 * u / 3.0 + u2 * u2 * u / 5.0;
        return u - 6.0 * j2 / c2 + 8.0 * j3 / (c2 * c) - 3.0 * j4 / (c2 * c2);
      };
      return k.norm * (P(ub) - P(ua));
    }
  }
}

/// Precomputed segment from r_i along b (in the kept dimensions) for repeated evaluation.
struct Segment {
  double length = 0.0;  ///< |b| in the kept dimensions, m
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  bool point = true;  ///< segment too short to resolve: use the point value at r_i
};

inline Segment make_segment(const KernelParams& k, const Eigen::Vector3d& b) {
  Segment s;
  s.length = b.norm();
  // Below 1e-6 w the point value differs from the segment mean by O(1e-12) relatively, and the
  // analytic differences F(ub) - F(ua) would start losing digits.
  s.point = !(s.length > 1e-6 * k.w);
  if (!s.point) s.dir = b / s.length;
  return s;
}

/// int_0^1 psi_D(|p - s b|) ds for a precomputed segment, from p2 = |p|^2 and t0 = p . dir
/// (p with zeros on averaged axes).
template <KernelType K, int D>
inline double segment_value(const KernelParams& k, const Segment& seg, double p2, double t0) {
  if (seg.point) return reduced<K, D>(k, p2);
  if constexpr (D == 0) {
    (void)t0;
    return 1.0;
  } else {
    if (t0 < -k.R || t0 > seg.length + k.R) return 0.0;  // beyond either end by more than R
    const double d2 = (D == 1) ? 0.0 : std::max(p2 - t0 * t0, 0.0);
    const double h2 = k.R2 - d2;
    if (h2 <= 0.0) return 0.0;
    const double h = std::sqrt(h2);
    const double ua = std::max(-t0, -h);
    const double ub = std::min(seg.length - t0, h);
    if (ub <= ua) return 0.0;
    return line_integral<K, D>(k, d2, ua, ub, seg.length < 0.1 * k.R) / seg.length;
  }
}

template <KernelType K, int D>
inline double segment_value(const KernelParams& k, const Segment& seg, const Eigen::Vector3d& p) {
  return segment_value<K, D>(k, seg, p.squaredNorm(), p.dot(seg.dir));
}

}  // namespace fingering::coarsegrain::detail

#include "fingering/coarsegrain/kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "kernel_impl.hpp"

namespace fingering::coarsegrain {

namespace detail {

KernelParams make_params(KernelType type, double w) {
  KernelParams k;
  k.w = w;
  k.inv_2w2 = 1.0 / (2.0 * w * w);
  switch (type) {
    case KernelType::kHeaviside:
      k.R = w;
      k.norm = 3.0 / (4.0 * kPi * w * w * w);
      break;
    case KernelType::kGaussian:
      // Renormalised for the cut-off at 3w: int_0^{3w} 4 pi r^2 exp(-r^2/2w^2) dr
      //   = 4 pi w^3 (sqrt(pi/2) erf(3/sqrt 2) - 3 exp(-9/2)).
      k.R = 3.0 * w;
      k.norm = 1.0 / (4.0 * kPi * w * w * w *
                      (std::sqrt(kPi / 2.0) * std::erf(3.0 / std::numbers::sqrt2) -
                       3.0 * kExpMinusNineHalves));
      break;
    case KernelType::kLucy:
      k.R = w;
      k.norm = 105.0 / (16.0 * kPi * w * w * w);
      break;
  }
  k.R2 = k.R * k.R;
  return k;
}

constexpr std::array<double, 4> kGauss4X = {
    -0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, 4> kGauss4W = {
    0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};

template <KernelType K>
static void fill_tables(const KernelParams& k, KernelTables& t) {
  constexpr bool gaussian = K == KernelType::kGaussian;
  const double inv_2w2 = gaussian ? k.inv_2w2 : 0.0;
  t.reduced.R = k.R;
  t.reduced.R2 = k.R2;
  t.reduced.inv_2w2 = inv_2w2;
  t.reduced.value.resize(ReducedTable::kNodes);
  for (int i = 0; i < ReducedTable::kNodes; ++i) {
    const double c = static_cast<double>(i) / (ReducedTable::kNodes - 1);
    const double rho2 =
        std::min(gaussian ? k.R2 * (1.0 - c * c) : k.R2 * c * c, k.R2 * (1.0 - 1e-15));
    t.reduced.value[static_cast<std::size_t>(i)] =
        reduced_exact<K, 2>(k, rho2) * std::exp(rho2 * inv_2w2);
  }
  t.line.R = k.R;
  t.line.inv_2w2 = inv_2w2;
  t.line.value.assign(static_cast<std::size_t>(LineTable::kLines) * LineTable::kSigma, 0.0);
  for (int i = 0; i < LineTable::kLines; ++i) {
    const double c = static_cast<double>(i) / (LineTable::kLines - 1);
    const double d2 = gaussian ? k.R2 * (1.0 - c * c) : k.R2 * c * c;
    const double h = std::sqrt(std::max(0.0, k.R2 - d2));
    if (h <= 0.0) continue;
    const double scale = std::exp(d2 * inv_2w2);
    double* row = t.line.value.data() + static_cast<std::size_t>(i) * LineTable::kSigma;
    double u_prev = 0.0;
    for (int j = 1; j < LineTable::kSigma; ++j) {
      const double sigma = static_cast<double>(j) / (LineTable::kSigma - 1);
      const double u = h * 2.0 * sigma / (1.0 + sigma * sigma);
      // 4-point Gauss-Legendre in theta (u = h sin theta) over each step: the steps are ~1/500
      // of the chord, so this is exact to rounding.
      const double ta = std::asin(std::clamp(u_prev / h, -1.0, 1.0));
      const double tb = std::asin(std::clamp(u / h, -1.0, 1.0));
      const double half = 0.5 * (tb - ta), mid = 0.5 * (ta + tb);
      double sum = 0.0;
      for (std::size_t q = 0; q < 4; ++q) {
        const double theta = mid + half * kGauss4X[q];
        const double v = h * std::sin(theta);
        sum += kGauss4W[q] * reduced_exact<K, 2>(k, d2 + v * v) * h * std::cos(theta);
      }
      row[j] = row[j - 1] + scale * half * sum;
      u_prev = u;
    }
  }
}

void attach_tables(KernelType type, KernelParams& k, KernelTables& tables) {
  switch (type) {
    case KernelType::kHeaviside:
      return;  // closed forms are cheaper than any table
    case KernelType::kGaussian:
      fill_tables<KernelType::kGaussian>(k, tables);
      break;
    case KernelType::kLucy:
      fill_tables<KernelType::kLucy>(k, tables);
      break;
  }
  k.reduced2 = &tables.reduced;
  k.line2 = &tables.line;
}

const GaussLegendre& gauss_legendre() {
  static const GaussLegendre gl = [] {
    GaussLegendre out;
    constexpr int n = kQuadraturePoints;
    for (int i = 0; i < n; ++i) {
      // Newton on P_n from the Chebyshev-like first guess; converges to machine precision.
      double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
      double dp = 0.0;
      for (int iter = 0; iter < 100; ++iter) {
        double p0 = 1.0;
        double p1 = x;
        for (int m = 2; m <= n; ++m) {
          const double p2 = ((2.0 * m - 1.0) * x * p1 - (m - 1.0) * p0) / m;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      out.x[static_cast<std::size_t>(i)] = x;
      out.weight[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    return out;
  }();
  return gl;
}

}  // namespace detail

std::string to_string(KernelType type) {
  switch (type) {
    case KernelType::kHeaviside:
      return "heaviside";
    case KernelType::kGaussian:
      return "gaussian";
    case KernelType::kLucy:
      return "lucy";
  }
  return "unknown";
}

KernelType parse_kernel(std::string_view text, std::string_view what) {
  if (text == "heaviside") return KernelType::kHeaviside;
  if (text == "gaussian") return KernelType::kGaussian;
  if (text == "lucy") return KernelType::kLucy;
  throw InputError(std::string(what) +
                   ": expected a kernel name (heaviside, gaussian or lucy), got '" +
                   std::string(text) + "'");
}

Kernel::Kernel(KernelType type, double width_m) : type_(type), width_m_(width_m) {
  if (!std::isfinite(width_m) || width_m <= 0.0) {
    throw InputError("coarse-graining width: expected a finite width > 0 m, got " +
                     number_text(width_m));
  }
  support_m_ = detail::make_params(type, width_m).R;
}

namespace {

template <KernelType K>
double reduced_dispatch(const detail::KernelParams& k, int dims, double rho2) {
  switch (dims) {
    case 0:
      return detail::reduced<K, 0>(k, rho2);
    case 1:
      return detail::reduced<K, 1>(k, rho2);
    case 2:
      return detail::reduced<K, 2>(k, rho2);
    case 3:
      return detail::reduced<K, 3>(k, rho2);
    default:
      FINGERING_ASSERT(false, "dims must be 0..3, got " + std::to_string(dims));
  }
  return 0.0;
}

template <KernelType K>
double segment_dispatch(const detail::KernelParams& k,
                        int dims,
                        const Eigen::Vector3d& p,
                        const Eigen::Vector3d& b) {
  const detail::Segment seg = detail::make_segment(k, b);
  switch (dims) {
    case 0:
      return detail::segment_value<K, 0>(k, seg, p);
    case 1:
      return detail::segment_value<K, 1>(k, seg, p);
    case 2:
      return detail::segment_value<K, 2>(k, seg, p);
    case 3:
      return detail::segment_value<K, 3>(k, seg, p);
    default:
      FINGERING_ASSERT(false, "dims must be 0..3, got " + std::to_string(dims));
  }
  return 0.0;
}

}  // namespace

double Kernel::reduced(int dims, double rho_m) const {
  const detail::KernelParams k = detail::make_params(type_, width_m_);
  const double rho2 = rho_m * rho_m;
  switch (type_) {
    case KernelType::kHeaviside:
      return reduced_dispatch<KernelType::kHeaviside>(k, dims, rho2);
    case KernelType::kGaussian:
      return reduced_dispatch<KernelType::kGaussian>(k, dims, rho2);
    case KernelType::kLucy:
      return reduced_dispatch<KernelType::kLucy>(k, dims, rho2);
  }
  return 0.0;
}

double Kernel::segment(int dims, const Eigen::Vector3d& p_m, const Eigen::Vector3d& b_m) const {
  const detail::KernelParams k = detail::make_params(type_, width_m_);
  switch (type_) {
    case KernelType::kHeaviside:
      return segment_dispatch<KernelType::kHeaviside>(k, dims, p_m, b_m);
    case KernelType::kGaussian:
      return segment_dispatch<KernelType::kGaussian>(k, dims, p_m, b_m);
    case KernelType::kLucy:
      return segment_dispatch<KernelType::kLucy>(k, dims, p_m, b_m);
  }
  return 0.0;
}

}  // namespace fingering::coarsegrain

#pragma once
// Coarse-graining kernels psi(r) (Weinhart, Thornton & Luding; the paper's ref. [38], Appendix B),
// each normalised to unit integral over 3D space, with their reductions to fewer dimensions and
// their integrals along a segment (the branch vector of a contact, Eq. B5).
//
// Conventions (width w in m):
//   Heaviside  psi = 1/V inside a sphere of radius w, V = 4/3 pi w^3 (the paper's G, Eq. B1).
//              Support radius w.
//   Gaussian   psi = C exp(-r^2 / (2 w^2)) for r < 3w, 0 beyond: w is the standard deviation
//              (MercuryCG's convention), and C renormalises for the spherical cut-off at 3w:
//              1/C = 4 pi w^3 (sqrt(pi/2) erf(3/sqrt 2) - 3 exp(-9/2)). Support radius 3w.
//   Lucy       psi = 105/(16 pi c^3) (1 - 6x^2 + 8x^3 - 3x^4), x = r/c <= 1, with c = w (the
//              width IS the support radius; MercuryCG's "cutoff" c). Support radius w.
//
// Reduced kernels: a grid that keeps D of the three axes (D = 3: x-y-z, D = 2: e.g. x-z,
// D = 1: z, D = 0: one value for the whole region) uses psi_D, the kernel integrated over the
// 3 - D averaged axes over all of R: psi_2(rho) = int psi(sqrt(rho^2 + y^2)) dy,
// psi_1(z) = int int psi dx dy, psi_0 = 1. All are analytic:
//   Heaviside  psi_2 = 2 sqrt(w^2 - rho^2) / V,  psi_1 = pi (w^2 - z^2) / V
//   Gaussian   psi_2 = C sqrt(2 pi) w exp(-rho^2/2w^2) erf(sqrt(9w^2 - rho^2) / (sqrt 2 w)),
//              psi_1 = 2 pi w^2 C (exp(-z^2/2w^2) - exp(-9/2))
//   Lucy       psi_1 = 105/(8c) (1/10 - a^2/2 + 3a^4/2 - 8a^5/5 + a^6/2), a = |z|/c;
//              psi_2 from the closed-form y-integral of the polynomial (see kernel.cpp).
#include <Eigen/Core>
#include <string>
#include <string_view>

namespace fingering::coarsegrain {

enum class KernelType { kHeaviside, kGaussian, kLucy };

/// "heaviside", "gaussian", "lucy".
std::string to_string(KernelType type);

/// Parses a kernel name (the names above, case-sensitive); throws InputError naming `what`
/// (a flag or file:line) and the accepted names otherwise.
KernelType parse_kernel(std::string_view text, std::string_view what);

class Kernel {
 public:
  /// Throws InputError when width_m is not finite and positive.
  Kernel(KernelType type, double width_m);

  KernelType type() const { return type_; }
  double width_m() const { return width_m_; }
  /// Radius beyond which psi (and every reduction of it) is zero: w, or 3w for the Gaussian.
  double support_m() const { return support_m_; }

  /// psi_D at distance rho_m within the D kept dimensions; unit 1/m^D. dims in 0..3.
  double reduced(int dims, double rho_m) const;
  /// The 3D kernel psi(r), 1/m^3.
  double value(double r_m) const { return reduced(3, r_m); }

  /// int_0^1 psi_D(|p - s b|) ds (unit 1/m^D): the kernel at field point r = r_i + p averaged
  /// along the segment r_i .. r_i + b. Only the components of p and b on the kept axes may be
  /// non-zero (the caller zeroes the averaged ones). Closed form for Heaviside (all D), Gaussian
  /// (D = 1, 3) and Lucy (D = 1); otherwise 2 x 10-point Gauss-Legendre over the part of the
  /// segment inside the support, split at the point nearest to p, in the variable
  /// u = h sin(theta) that makes the integrand smooth at the support (agrees with a 50,000-point
  /// brute-force quadrature to 1e-7 of psi_D(0), tested).
  double segment(int dims, const Eigen::Vector3d& p_m, const Eigen::Vector3d& b_m) const;

 private:
  KernelType type_;
  double width_m_;
  double support_m_;
};

}  // namespace fingering::coarsegrain

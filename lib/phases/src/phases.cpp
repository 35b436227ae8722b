#include "fingering/phases/phases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"

namespace fingering::phases {
namespace {

// "40000", "4.2e+10": sizes for messages.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 1e9 ? "%.0f" : "%.3g", v);
  return buf;
}

}  // namespace

void validate(const PhaseRule& rule) {
  const bool by_type = !rule.heavy_types.empty() || !rule.light_types.empty();
  const bool by_radius = rule.radius_threshold_m > 0;
  const bool by_density = rule.density_threshold_kg_m3 > 0;
  const auto& n = rule.names;
  if (by_type + by_radius + by_density == 0) {
    throw InputError(n.heavy_types + "/" + n.light_types + ": required (or " + n.radius_threshold +
                     " or " + n.density_threshold + ") to tell heavy from light particles");
  }
  if (by_type + by_radius + by_density != 1) {
    throw InputError("phases: give exactly one of " + n.heavy_types + "/" + n.light_types + ", " +
                     n.radius_threshold + " or " + n.density_threshold);
  }
  for (int t : rule.heavy_types)
    require_count_in_range(t, 1, 1000000000, n.heavy_types, "LIGGGHTS types start at 1");
  for (int t : rule.light_types)
    require_count_in_range(t, 1, 1000000000, n.light_types, "LIGGGHTS types start at 1");
}

std::vector<std::uint8_t> classify(const particles::Snapshot& s, const PhaseRule& rule) {
  validate(rule);
  const bool by_type = !rule.heavy_types.empty() || !rule.light_types.empty();
  const bool by_radius = rule.radius_threshold_m > 0;
  const auto& n = rule.names;
  std::vector<std::uint8_t> heavy(s.size());
  if (by_type) {
    if (!s.has_type()) {
      throw InputError(s.source + ": the dump has no 'type' column, needed by " + n.heavy_types);
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int t = s.type[i];
      const bool h =
          std::find(rule.heavy_types.begin(), rule.heavy_types.end(), t) != rule.heavy_types.end();
      const bool l =
          std::find(rule.light_types.begin(), rule.light_types.end(), t) != rule.light_types.end();
      if (h == l) {
        throw InputError(s.source + ": particle id " + std::to_string(s.id[i]) + " has type " +
                         std::to_string(t) +
                         (h ? ", listed as both heavy and light"
                            : ", in neither " + n.heavy_types + " nor " + n.light_types));
      }
      heavy[i] = h ? 1 : 0;
    }
  } else if (by_radius) {
    if (!s.has_radius()) {
      throw InputError(s.source + ": the dump has no radius or diameter column, needed by " +
                       n.radius_threshold);
    }
    for (std::size_t i = 0; i < s.size(); ++i) heavy[i] = s.radius_m[i] < rule.radius_threshold_m;
  } else {
    std::vector<double> rho = s.density_kg_per_m3;
    if (rho.size() != s.size()) {
      if (!s.has_mass() || !s.has_radius()) {
        throw InputError(s.source +
                         ": the dump has neither density nor mass and radius, "
                         "needed by " +
                         n.density_threshold);
      }
      rho.resize(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) {
        rho[i] = s.mass_kg[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(s.radius_m[i], 3));
      }
    }
    for (std::size_t i = 0; i < s.size(); ++i) heavy[i] = rho[i] > rule.density_threshold_kg_m3;
  }
  return heavy;
}

namespace {

struct Frame {
  double x_lo, x_hi, z_lo, z_hi, y_lo, y_hi, px_per_m;
  int width, height;
};

Frame frame_of(const particles::Snapshot& s, const RenderOptions& o) {
  Frame f{o.x_lo, o.x_hi, o.z_lo, o.z_hi, o.y_lo, o.y_hi, o.px_per_m, 0, 0};
  if (!(f.x_hi > f.x_lo)) {
    f.x_lo = s.box.lo.x();
    f.x_hi = s.box.hi.x();
  }
  if (!(f.z_hi > f.z_lo)) {
    f.z_lo = s.box.lo.z();
    f.z_hi = s.box.hi.z();
  }
  if (!(o.px_per_m > 0) || !(f.x_hi > f.x_lo) || !(f.z_hi > f.z_lo)) {
    throw InputError(s.source + ": cannot render: empty region or resolution");
  }
  // In double first: a typo such as --render-px-per-mm 1e300 must not overflow the int.
  const double w = std::round((f.x_hi - f.x_lo) * o.px_per_m);
  const double h = std::round((f.z_hi - f.z_lo) * o.px_per_m);
  if (!(w >= 8 && h >= 8 && w <= 20000 && h <= 20000)) {
    throw InputError(s.source + ": rendered image would be " + num(w) + "x" + num(h) +
                     " px (8..20000 per side); choose another " + o.px_per_m_name);
  }
  // Two float thickness images, the grey image and the mask (4 + 4 + 1 + 1 bytes a pixel).
  require_memory_budget(10.0 * w * h,
                        default_memory_limit_bytes(),
                        "rendering a " + num(w) + "x" + num(h) + " px image",
                        "choose a smaller " + o.px_per_m_name);
  f.width = static_cast<int>(w);
  f.height = static_cast<int>(h);
  return f;
}

// Thickness through the slab of each phase, per pixel: sum of sphere chords 2 sqrt(r^2 - d^2).
void thickness(const particles::Snapshot& s,
               const std::vector<std::uint8_t>& heavy,
               const Frame& f,
               cv::Mat& th_heavy,
               cv::Mat& th_light) {
  FINGERING_ASSERT(heavy.size() == s.size(), "one phase flag per particle");
  th_heavy = cv::Mat::zeros(f.height, f.width, CV_32F);
  th_light = cv::Mat::zeros(f.height, f.width, CV_32F);
  const double pix = 1.0 / f.px_per_m;
  const bool slab = f.y_hi > f.y_lo;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = s.radius_m[i];
    const double cy = s.position_m[i].y();
    if (slab && (cy + r <= f.y_lo || cy - r >= f.y_hi)) continue;   // wholly outside the slab
    const double cx = (s.position_m[i].x() - f.x_lo) * f.px_per_m;  // pixel units
    const double cz = (f.z_hi - s.position_m[i].z()) * f.px_per_m;
    const double rp = r * f.px_per_m;
    const int c0 = std::max(0, static_cast<int>(std::floor(cx - rp)));
    const int c1 = std::min(f.width - 1, static_cast<int>(std::ceil(cx + rp)));
    const int r0 = std::max(0, static_cast<int>(std::floor(cz - rp)));
    const int r1 = std::min(f.height - 1, static_cast<int>(std::ceil(cz + rp)));
    cv::Mat& target = heavy[i] ? th_heavy : th_light;
    for (int row = r0; row <= r1; ++row) {
      float* p = target.ptr<float>(row);
      const double dz = (row + 0.5 - cz) * pix;
      for (int col = c0; col <= c1; ++col) {
        const double dx = (col + 0.5 - cx) * pix;
        const double d2 = r * r - dx * dx - dz * dz;
        if (!(d2 > 0)) continue;
        const double h = std::sqrt(d2);
        // The chord's part inside the slab (all of it without a slab).
        const double len = slab ? std::min(cy + h, f.y_hi) - std::max(cy - h, f.y_lo) : 2.0 * h;
        if (len > 0) p[col] += static_cast<float>(len);
      }
    }
  }
}

// Both phases' thickness maps of the rendered region (the shared first step of the renderings).
void slab_thickness(const particles::Snapshot& s,
                    const std::vector<std::uint8_t>& heavy,
                    const RenderOptions& o,
                    cv::Mat& th,
                    cv::Mat& tl) {
  if (!s.has_radius()) {
    throw InputError(s.source + ": the dump has no radius column, needed to render the slab");
  }
  thickness(s, heavy, frame_of(s, o), th, tl);
}

}  // namespace

cv::Mat render_grey(const particles::Snapshot& s,
                    const std::vector<std::uint8_t>& heavy,
                    const RenderOptions& o) {
  cv::Mat th, tl;
  slab_thickness(s, heavy, o, th, tl);
  cv::Mat grey(th.rows, th.cols, CV_8U);
  for (int row = 0; row < th.rows; ++row) {
    for (int col = 0; col < th.cols; ++col) {
      const float h = th.at<float>(row, col), l = tl.at<float>(row, col);
      grey.at<std::uint8_t>(row, col) = (h == 0 && l == 0) ? 0 : (h > l ? 200 : 50);
    }
  }
  return grey;
}

cv::Mat heavy_mask_from_grey(const cv::Mat& grey) {
  cv::Mat mask(grey.rows, grey.cols, CV_8U);
  for (int col = 0; col < grey.cols; ++col) {
    std::uint8_t above = 255;  // the air above the bed counts as heavy
    for (int row = 0; row < grey.rows; ++row) {
      const std::uint8_t g = grey.at<std::uint8_t>(row, col);
      const std::uint8_t v = g == 0 ? above : (g == 200 ? 255 : 0);
      mask.at<std::uint8_t>(row, col) = v;
      above = v;
    }
  }
  return mask;
}

cv::Mat render_heavy_mask(const particles::Snapshot& s,
                          const std::vector<std::uint8_t>& heavy,
                          const RenderOptions& o) {
  return heavy_mask_from_grey(render_grey(s, heavy, o));
}

ParticleInterface particle_interface(const particles::Snapshot& s,
                                     const std::vector<std::uint8_t>& heavy,
                                     double dx,
                                     double dz,
                                     double x_lo,
                                     double x_hi,
                                     double z_lo,
                                     double z_hi) {
  if (!(dx > 0) || !(dz > 0) || !(x_hi > x_lo) || !(z_hi > z_lo)) {
    throw InputError("particle interface: column width, bin height and region must be positive");
  }
  if (!s.has_radius()) {
    throw InputError(s.source + ": the dump has no radius column, needed for volumes");
  }
  // Sizes in double before any allocation: --bin-mm 1e-9 asked for 4e10 x 4e10 bins, which
  // overflowed the product and ended in std::bad_alloc.
  const double nx_d = std::max(1.0, std::floor((x_hi - x_lo) / dx));
  const double nz_d = std::max(1.0, std::ceil((z_hi - z_lo) / dz));
  require_memory_budget(
      2.0 * sizeof(double) * nx_d * nz_d,
      default_memory_limit_bytes(),
      "the particle interface grid of " + num(nx_d) + " columns x " + num(nz_d) + " bins",
      "use wider columns or taller bins");
  const auto nx = static_cast<std::size_t>(nx_d);
  const auto nz = static_cast<std::size_t>(nz_d);
  const double cdx = (x_hi - x_lo) / static_cast<double>(nx);
  std::vector<double> vh(nx * nz, 0.0), vl(nx * nz, 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& p = s.position_m[i];
    if (p.x() < x_lo || p.x() >= x_hi || p.z() < z_lo || p.z() >= z_hi) continue;
    const auto cx = std::min(nx - 1, static_cast<std::size_t>((p.x() - x_lo) / cdx));
    const auto cz = std::min(nz - 1, static_cast<std::size_t>((p.z() - z_lo) / dz));
    const double v = std::pow(s.radius_m[i], 3);  // 4/3 pi cancels in the fraction
    (heavy[i] ? vh : vl)[cx * nz + cz] += v;
  }
  ParticleInterface out;
  for (std::size_t c = 0; c < nx; ++c) {
    out.x_m.push_back((static_cast<double>(c) + 0.5) * cdx);
    double z = 0;
    bool found = false;
    double prev_f = 1.0, prev_z = z_hi;  // above the bed: heavy (fraction 1)
    for (std::size_t b = nz; b-- > 0;) {
      const double tot = vh[c * nz + b] + vl[c * nz + b];
      if (tot <= 0) continue;  // empty bins (air, gaps) do not change the running phase
      const double frac = vh[c * nz + b] / tot;
      const double zc = z_lo + (static_cast<double>(b) + 0.5) * dz;
      if (frac < 0.5) {
        z = prev_f == frac ? zc : zc + (prev_z - zc) * (0.5 - frac) / (prev_f - frac);
        z = std::min(z, prev_z);
        found = true;
        break;
      }
      prev_f = frac;
      prev_z = zc;
    }
    out.z_m.push_back(found ? z - z_lo : 0.0);
    out.valid.push_back(found ? 1 : 0);
  }
  return out;
}

particles::Box analysis_region(const particles::Snapshot& s) {
  particles::Box r = s.box;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double rad = s.has_radius() ? s.radius_m[i] : 0.0;
    lo = lo.cwiseMin(s.position_m[i] - Eigen::Vector3d::Constant(rad));
    hi = hi.cwiseMax(s.position_m[i] + Eigen::Vector3d::Constant(rad));
  }
  for (int a = 0; a < 2; ++a) {
    if (s.box.periodic[static_cast<std::size_t>(a)] || s.size() == 0) continue;
    r.lo[a] = std::max(s.box.lo[a], lo[a]);
    r.hi[a] = std::min(s.box.hi[a], hi[a]);
  }
  return r;
}

}  // namespace fingering::phases

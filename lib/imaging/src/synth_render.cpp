// Rendering of a synthetic frame: the interstice shade per phase, the discs (advected with the
// interface: a grain keeps its phase), the walls, pixel noise and specular highlights, drawn from
// one per-frame random stream in that order (the grain rows the advection brings in from beyond
// the frame from a second one, so the first does not depend on the model).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "fingering/imaging/synth.hpp"
#include "synth_model.hpp"

namespace fingering::imaging {
namespace {

using detail::cap_span;

// Independent, reproducible stream per frame: the same frame gives the same pixels whatever
// the thread count or the order frames are rendered in.
std::mt19937_64 frame_rng(std::uint64_t seed, std::size_t frame, std::uint32_t tag) {
  const auto f = static_cast<std::uint64_t>(frame);
  std::seed_seq seq{static_cast<std::uint32_t>(seed),
                    static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(f),
                    static_cast<std::uint32_t>(f >> 32),
                    tag};
  return std::mt19937_64(seq);
}
constexpr std::uint32_t kFrameStream = 0x5eed1234u;
constexpr std::uint32_t kOuterRowStream = 0xd15c0001u;

// The model of one frame in pixels: heights at the interior column centres (px above the bottom
// edge), the cap, and the interface's displacement terms for the advection of the grains. Disc
// centres between columns interpolate linearly (the model varies on the scale of the box, not
// px).
struct PixelModel {
  std::vector<double> zcol;
  SynthCap cap;
  double ppm = 0.0;
  int cols = 0;
  double z0_px = 0.0;                           ///< mean height: the reference the grains move from
  std::vector<detail::DisplacementTerm> terms;  ///< in px and rad/px
  double share = 1.0;  ///< advection_share: of the interface's displacement, what the grains follow

  double z_px_at(double x_px) const {  // x_px from the left wall, continuous
    const double u = std::clamp(x_px - 0.5, 0.0, static_cast<double>(cols - 1));
    const auto i = static_cast<std::size_t>(u);
    const std::size_t j = std::min(i + 1, static_cast<std::size_t>(cols - 1));
    const double f = u - static_cast<double>(i);
    return zcol[i] * (1.0 - f) + zcol[j] * f;
  }
  bool in_cap(double x_px, double h_px) const {
    double bottom = 0.0;
    double top = 0.0;
    return cap_span(cap, x_px / ppm, bottom, top) && h_px >= bottom * ppm && h_px <= top * ppm;
  }
};

PixelModel pixel_model(const SynthOptions& o, std::size_t frame) {
  const double t = frame_time_s(o, frame);
  const std::vector<double> xi = fluctuation_m(o, frame);
  PixelModel m;
  m.cap = detail::cap_with(o, t, xi);
  m.ppm = o.px_per_m;
  m.cols = o.width_px - 2 * o.wall_px;
  m.zcol.resize(static_cast<std::size_t>(m.cols));
  for (int c = 0; c < m.cols; ++c) {
    m.zcol[static_cast<std::size_t>(c)] = detail::z_with(o, (c + 0.5) / m.ppm, t, xi) * m.ppm;
  }
  m.z0_px = mean_height_m(o) * m.ppm;
  m.terms = detail::displacement_terms(o, t, xi);
  m.share = detail::advection_share(m.terms);
  for (detail::DisplacementTerm& d : m.terms) {
    d.amplitude_m *= m.ppm;  // now px
    d.k_rad_per_m /= m.ppm;  // now rad/px
  }
  return m;
}

// The grains move with the material. A mode a(t) cos(kx) of a Rayleigh-Taylor interface displaces
// the material on both sides by a(t) cos(kx) exp(-k |z - z0|) vertically (the linear
// eigenfunction; docs/imaging.md, "Grain texture"), so a grain whose site is at height h in the
// flat reference bed (the interface at z0) is at h + D(x, h), D the sum of the terms so decayed
// (times the share g); at h = z0 and g = 1, D is the interface's own displacement and the column
// map is monotone, so a grain above z0 stays above the interface: it keeps its phase. The
// horizontal part of the eigenfunction is left out: with slip at the interface it would move a
// grain on the interface off it at second order (k a^2).
class Advection {
 public:
  // The sites of one lattice, at columns x_px (from the left wall).
  Advection(const PixelModel& m, const std::vector<double>& x_px)
      : m_(m), n_(m.terms.size()), eta_(x_px.size(), 0.0) {
    cos_.resize(x_px.size() * n_);
    for (std::size_t i = 0; i < x_px.size(); ++i) {
      for (std::size_t t = 0; t < n_; ++t) {
        const detail::DisplacementTerm& d = m.terms[t];
        cos_[i * n_ + t] = d.amplitude_m * std::cos(d.k_rad_per_m * x_px[i] + d.phase_rad);
        eta_[i] += cos_[i * n_ + t];
      }
    }
    decay_.resize(n_);
  }
  // The decays of a row at reference height h_px; terms decayed below 1e-12 are dropped.
  void set_row(double h_px) {
    active_.clear();
    const double dz = std::abs(h_px - m_.z0_px);
    for (std::size_t t = 0; t < n_; ++t) {
      const double e = m_.terms[t].k_rad_per_m * dz;
      if (e < 27.6) {  // exp(-27.6) = 1e-12
        active_.push_back(t);
        decay_[t] = std::exp(-e);
      }
    }
  }
  // Displacement of the site in column i of the current row (px, up positive).
  double displacement_px(std::size_t i) const {
    double d = 0.0;
    for (std::size_t t : active_) d += cos_[i * n_ + t] * decay_[t];
    return m_.share * d;
  }
  // The interface's height above z0 at column i (the same sum, not decayed, at g = 1).
  double interface_px(std::size_t i) const { return eta_[i]; }
  // The largest displacement of any site of the current row.
  double max_displacement_px() const {
    double d = 0.0;
    for (std::size_t t : active_) d += std::abs(m_.terms[t].amplitude_m) * decay_[t];
    return m_.share * d;
  }

 private:
  const PixelModel& m_;
  std::size_t n_;
  std::vector<double> cos_;  // [site column][term]: amplitude cos(k x + phase)
  std::vector<double> eta_;  // [site column]: the interface's displacement
  std::vector<double> decay_;
  std::vector<std::size_t> active_;
};

// 1. Interstices: the shade between the discs of each phase. Pixel row r (centre at height
// H - r - 0.5 px) is heavy above the model, r < H - 0.5 - z, or inside the cap.
void paint_interstices(const SynthOptions& o, const PixelModel& m, cv::Mat& canvas) {
  const int H = o.height_px;
  const int cols = m.cols;
  std::vector<double> split(static_cast<std::size_t>(cols));
  std::vector<double> cap_r0(static_cast<std::size_t>(cols), 1.0);
  std::vector<double> cap_r1(static_cast<std::size_t>(cols), 0.0);
  for (int c = 0; c < cols; ++c) {
    const auto j = static_cast<std::size_t>(c);
    split[j] = H - 0.5 - m.zcol[j];
    double bottom = 0.0;
    double top = 0.0;
    if (cap_span(m.cap, (c + 0.5) / m.ppm, bottom, top)) {
      cap_r0[j] = H - 0.5 - top * m.ppm;     // h <= top
      cap_r1[j] = H - 0.5 - bottom * m.ppm;  // h >= bottom
    }
  }
  const auto heavy_gap = static_cast<float>(o.heavy_gap_grey);
  const auto light_gap = static_cast<float>(o.light_gap_grey);
  for (int r = 0; r < H; ++r) {
    float* row = canvas.ptr<float>(r) + o.wall_px;
    const double rr = r;
    for (int c = 0; c < cols; ++c) {
      const auto j = static_cast<std::size_t>(c);
      const bool heavy = rr < split[j] || (rr >= cap_r0[j] && rr <= cap_r1[j]);
      row[c] = heavy ? heavy_gap : light_gap;
    }
  }
}

// 2. Discs on a jittered hexagonal lattice per phase, fixed in the reference bed and advected
// (Advection): a disc belongs to the phase its advected site lies in (above the interface, or in
// the cap: heavy). With g = 1 that is its site's phase in the reference bed, for the whole movie;
// the cap is painted, not advected. Its jitter, size and grey are drawn anew each frame (the
// grains rattle about their sites). Rows beyond the frame are added while the advection could
// bring their grains into it. Light first, heavy on top: small heavy grains settle into the light
// ones' gaps.
void draw_discs(const SynthOptions& o,
                const PixelModel& m,
                std::mt19937_64& frame_stream,
                std::mt19937_64& outer_stream,
                cv::Mat& canvas) {
  const int H = o.height_px;
  const int cols = m.cols;
  const int wall = o.wall_px;
  const double ppm = m.ppm;
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int phase = 0; phase < 2; ++phase) {
    const bool heavy_phase = phase == 1;
    const double d_px = (heavy_phase ? o.d_heavy_m : o.d_light_m) * ppm;
    const double cell = o.spacing * d_px;
    const double row_step = cell * std::sqrt(3.0) / 2.0;
    // One distribution per stream: a normal distribution keeps the second value of a pair.
    std::normal_distribution<double> frame_grey(heavy_phase ? o.heavy_grey : o.light_grey,
                                                heavy_phase ? o.heavy_grey_sd : o.light_grey_sd);
    std::normal_distribution<double> outer_grey = frame_grey;
    const int n_cols = static_cast<int>(cols / cell) + 2;
    // Site columns of the even rows, then of the odd ones (offset half a cell).
    std::vector<double> site_x;
    for (int parity = 0; parity < 2; ++parity) {
      for (int i = -1; i < n_cols; ++i) site_x.push_back((i + 0.5) * cell + 0.5 * cell * parity);
    }
    Advection advect(m, site_x);
    const double reach = 0.5 * d_px * (1.0 + o.polydispersity) + o.jitter * cell + 1.0;
    const auto row_needed = [&](int j) {      // can a grain of row j show in the frame?
      const double y = (j + 0.5) * row_step;  // from the top edge
      advect.set_row(H - y);
      const double outside = std::max(-y, y - H);
      return outside <= advect.max_displacement_px() + reach;
    };
    // Rows -1 .. n_rows - 1 cover the frame; those beyond, while needed, draw from outer_stream.
    const int n_rows = static_cast<int>(H / row_step) + 2;
    int j_first = -1;
    while (row_needed(j_first - 1)) --j_first;
    int j_end = n_rows;
    while (row_needed(j_end)) ++j_end;
    for (int j = j_first; j < j_end; ++j) {
      const bool inner = j >= -1 && j < n_rows;
      std::mt19937_64& rng = inner ? frame_stream : outer_stream;
      std::normal_distribution<double>& grey = inner ? frame_grey : outer_grey;
      const double y_site = (j + 0.5) * row_step;  // from the top edge, in the reference bed
      const double h_site = H - y_site;
      advect.set_row(h_site);
      const std::size_t first = (j % 2 != 0) ? static_cast<std::size_t>(n_cols + 1) : 0;
      for (int i = -1; i < n_cols; ++i) {
        // Draw all random numbers before any test so the stream does not depend on the model.
        const double jx = uni(rng) * o.jitter * cell;
        const double jy = uni(rng) * o.jitter * cell;
        const double radius = 0.5 * d_px * (1.0 + o.polydispersity * uni(rng));
        double g = std::clamp(grey(rng), 0.0, 255.0);
        if (o.heavy == HeavyPhase::kDark) g = 255.0 - g;  // the particles swap shades
        const std::size_t site = first + static_cast<std::size_t>(i + 1);
        const double h = h_site + advect.displacement_px(site);  // the advected site
        const bool heavy = h > m.z0_px + advect.interface_px(site) || m.in_cap(site_x[site], h);
        if (heavy != heavy_phase) continue;
        const double x = site_x[site] + jx;  // from the left wall
        const double y = H - h + jy;         // from the top edge
        if (x < 0.0 || x >= cols) continue;
        // cv::circle puts integer coordinates at pixel centres; shift 4 = 1/16 px precision.
        const cv::Point centre(static_cast<int>(std::lround((x + wall - 0.5) * 16.0)),
                               static_cast<int>(std::lround((y - 0.5) * 16.0)));
        cv::circle(canvas,
                   centre,
                   static_cast<int>(std::lround(radius * 16.0)),
                   cv::Scalar(g),
                   cv::FILLED,
                   cv::LINE_8,
                   4);
      }
    }
  }
}

// 3. Pixel noise. cv::RNG is a local object seeded from this frame's stream (no global RNG);
// it fills a million normals several times faster than std::normal_distribution.
void add_pixel_noise(const SynthOptions& o, std::mt19937_64& rng, cv::Mat& canvas) {
  if (!(o.noise_sd > 0.0)) return;
  cv::RNG cvrng(rng());
  cv::Mat noise(o.height_px, o.width_px, CV_32F);
  cvrng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise_sd);
  canvas += noise;
}

// 4. Specular highlights: saturated spots in both phases (after the noise, so they saturate).
void add_highlights(const SynthOptions& o, std::mt19937_64& rng, cv::Mat& canvas) {
  const int H = o.height_px;
  const int wall = o.wall_px;
  const int cols = o.width_px - 2 * wall;
  const double area = static_cast<double>(cols) * H;
  const auto spots = static_cast<long>(std::lround(o.highlights_per_mpx * area * 1e-6));
  const double margin = o.highlight_radius_px;  // keep spots off the walls
  std::uniform_real_distribution<double> ux(margin, cols - margin);
  std::uniform_real_distribution<double> uy(0.0, H);
  for (long s = 0; s < spots; ++s) {
    const double x = ux(rng);
    const double y = uy(rng);
    const cv::Point centre(static_cast<int>(x) + wall, static_cast<int>(y));
    if (o.highlight_radius_px == 0) {
      canvas.at<float>(centre) = 255.0f;
    } else {
      cv::circle(canvas, centre, o.highlight_radius_px, cv::Scalar(255.0), cv::FILLED, cv::LINE_8);
    }
  }
}

}  // namespace

cv::Mat render_frame(const SynthOptions& o, std::size_t frame) {
  const int W = o.width_px;
  const int H = o.height_px;
  const int wall = o.wall_px;
  std::mt19937_64 rng = frame_rng(o.seed, frame, kFrameStream);
  std::mt19937_64 outer = frame_rng(o.seed, frame, kOuterRowStream);
  const PixelModel model = pixel_model(o, frame);

  cv::Mat canvas(H, W, CV_32F);
  paint_interstices(o, model, canvas);
  draw_discs(o, model, rng, outer, canvas);
  if (wall > 0) {  // after the discs, which may have spilled onto the walls
    canvas(cv::Rect(0, 0, wall, H)).setTo(o.wall_grey);
    canvas(cv::Rect(W - wall, 0, wall, H)).setTo(o.wall_grey);
  }
  add_pixel_noise(o, rng, canvas);
  add_highlights(o, rng, canvas);

  cv::Mat out;
  if (o.bit_depth == 16) {
    canvas.convertTo(out, CV_16U, 257.0);  // 255 -> 65535; noise keeps sub-8-bit detail
  } else {
    canvas.convertTo(out, CV_8U);  // rounds and saturates
  }
  return out;
}

}  // namespace fingering::imaging

// Rendering of a synthetic frame: the interstice shade per phase, the discs, the walls, pixel
// noise and specular highlights, drawn from one per-frame random stream in that order.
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
std::mt19937_64 frame_rng(std::uint64_t seed, std::size_t frame) {
  const auto f = static_cast<std::uint64_t>(frame);
  std::seed_seq seq{static_cast<std::uint32_t>(seed),
                    static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(f),
                    static_cast<std::uint32_t>(f >> 32),
                    0x5eed1234u};
  return std::mt19937_64(seq);
}

// The model of one frame in pixels: heights at the interior column centres (px above the bottom
// edge) and the cap. Disc centres between columns interpolate linearly (the model varies on the
// scale of the box, not px).
struct PixelModel {
  std::vector<double> zcol;
  SynthCap cap;
  double ppm = 0.0;
  int cols = 0;

  double z_px_at(double x_px) const {  // x_px from the left wall, continuous
    const double u = std::clamp(x_px - 0.5, 0.0, static_cast<double>(cols - 1));
    const auto i = static_cast<std::size_t>(u);
    const std::size_t j = std::min(i + 1, static_cast<std::size_t>(cols - 1));
    const double f = u - static_cast<double>(i);
    return zcol[i] * (1.0 - f) + zcol[j] * f;
  }
  // Heavy test at a continuous point: x_px from the left wall, h_px above the bottom edge.
  bool heavy_at(double x_px, double h_px) const {
    if (h_px > z_px_at(x_px)) return true;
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
  return m;
}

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

// 2. Discs on a jittered hexagonal lattice per phase; a disc belongs to the phase its centre
// lies in. Light first, heavy on top: small heavy grains settle into the light ones' gaps.
void draw_discs(const SynthOptions& o, const PixelModel& m, std::mt19937_64& rng, cv::Mat& canvas) {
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
    std::normal_distribution<double> grey(heavy_phase ? o.heavy_grey : o.light_grey,
                                          heavy_phase ? o.heavy_grey_sd : o.light_grey_sd);
    const int n_rows = static_cast<int>(H / row_step) + 2;
    const int n_cols = static_cast<int>(cols / cell) + 2;
    for (int j = -1; j < n_rows; ++j) {
      const double offset = (j % 2 != 0) ? 0.5 * cell : 0.0;
      for (int i = -1; i < n_cols; ++i) {
        // Draw all random numbers before any test so the stream does not depend on the model.
        const double jx = uni(rng) * o.jitter * cell;
        const double jy = uni(rng) * o.jitter * cell;
        const double radius = 0.5 * d_px * (1.0 + o.polydispersity * uni(rng));
        double g = std::clamp(grey(rng), 0.0, 255.0);
        if (o.heavy == HeavyPhase::kDark) g = 255.0 - g;  // the particles swap shades
        const double x = (i + 0.5) * cell + offset + jx;  // from the left wall
        const double y = (j + 0.5) * row_step + jy;       // from the top edge
        if (x < 0.0 || x >= cols) continue;
        if (m.heavy_at(x, H - y) != heavy_phase) continue;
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
  std::mt19937_64 rng = frame_rng(o.seed, frame);
  const PixelModel model = pixel_model(o, frame);

  cv::Mat canvas(H, W, CV_32F);
  paint_interstices(o, model, canvas);
  draw_discs(o, model, rng, canvas);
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

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/imaging/frame_source.hpp"

namespace fingering::imaging {
namespace {

std::string trimmed(const std::string& line) {
  std::size_t a = 0;
  std::size_t b = line.size();
  while (a < b && (line[a] == ' ' || line[a] == '\t' || line[a] == '\r')) ++a;
  while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r')) --b;
  return line.substr(a, b - a);
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

FrameClock FrameClock::from_fps(double fps, const std::string& what) {
  // High-speed cameras reach ~1e6 frames/s; beyond that a value is a typo (--fps 1e308 was
  // accepted and analysed, with every frame at t = 0).
  require_in_range(fps, Range::above(0.0, 1e6), what, "a camera frame rate", "frames/s");
  FrameClock clock;
  clock.fps_ = fps;
  return clock;
}

FrameClock FrameClock::from_csv(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw InputError(csv.string() + ": cannot open timestamp file");
  FrameClock clock;
  clock.csv_ = csv;
  std::string line;
  std::size_t line_no = 0;
  bool seen_content = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string text = trimmed(line);
    if (text.empty()) continue;
    const std::string where = csv.string() + ":" + std::to_string(line_no);
    if (text.find(',') != std::string::npos || text.find(';') != std::string::npos) {
      throw InputError(where + ": expected one time in s per line, got '" + text + "'");
    }
    double t = 0.0;
    try {
      t = parse_double(text, where);
    } catch (const InputError&) {
      // Only the first non-blank line may be a header (e.g. "time_s").
      if (!seen_content) {
        seen_content = true;
        continue;
      }
      throw InputError(where + ": expected a time in s, got '" + text + "'");
    }
    seen_content = true;
    if (!clock.times_.empty() && !(t > clock.times_.back())) {
      throw InputError(where + ": time " + number_text(t) + " s is not after the previous time " +
                       number_text(clock.times_.back()) + " s (timestamps must increase)");
    }
    clock.times_.push_back(t);
  }
  if (clock.times_.empty()) throw InputError(csv.string() + ": no timestamps");
  return clock;
}

double FrameClock::time_s(std::size_t index) const {
  if (times_.empty()) return static_cast<double>(index) / fps_;
  if (index >= times_.size()) {
    throw InputError(csv_.string() + ": no timestamp for frame " + std::to_string(index) +
                     " (the file has " + std::to_string(times_.size()) + ")");
  }
  return times_[index];
}

void FrameClock::require_frames(std::size_t frames) const {
  if (times_.empty()) return;
  if (times_.size() != frames) {
    throw InputError(csv_.string() + ": " + std::to_string(times_.size()) + " timestamps for " +
                     std::to_string(frames) + " frames (expected one per frame)");
  }
}

}  // namespace fingering::imaging

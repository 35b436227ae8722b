#include "fingering/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// "8.8 s", "12 min 5 s", "3 h 20 min": an ETA people read at a glance.
std::string duration_text(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "?";
  if (s < 60) return fixed(s, 1) + " s";
  const auto total = static_cast<long long>(std::llround(s));
  if (total < 3600) return std::to_string(total / 60) + " min " + std::to_string(total % 60) + " s";
  return std::to_string(total / 3600) + " h " + std::to_string(total % 3600 / 60) + " min";
}

}  // namespace

ProgressMode parse_progress_mode(std::string_view word, std::string_view what) {
  if (word == "auto") return ProgressMode::kAuto;
  if (word == "bar") return ProgressMode::kBar;
  if (word == "lines") return ProgressMode::kLines;
  if (word == "none") return ProgressMode::kNone;
  throw InputError(std::string(what) + ": expected auto, bar, lines or none, got '" +
                   std::string(word) + "'");
}

std::string_view progress_mode_name(ProgressMode mode) {
  switch (mode) {
    case ProgressMode::kAuto:
      return "auto";
    case ProgressMode::kBar:
      return "bar";
    case ProgressMode::kLines:
      return "lines";
    case ProgressMode::kNone:
      break;
  }
  return "none";
}

Progress::Progress(std::string label, std::size_t total, ProgressMode mode, ProgressOptions options)
    : label_(std::move(label)),
      total_(total),
      mode_(mode == ProgressMode::kAuto ? resolve(mode, false) : mode),
      options_(std::move(options)),
      start_tp_(std::chrono::steady_clock::now()) {
  if (options_.out == nullptr) options_.out = stderr;
  start_s_ = now_s();
  last_draw_s_ = start_s_;
}

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : Progress(std::move(label), total, enabled ? ProgressMode::kAuto : ProgressMode::kNone) {}

Progress::~Progress() { finish(); }

ProgressMode Progress::resolve(ProgressMode requested, bool quiet) {
  if (quiet) return ProgressMode::kNone;
  if (requested != ProgressMode::kAuto) return requested;
  return ::isatty(STDERR_FILENO) == 1 ? ProgressMode::kBar : ProgressMode::kLines;
}

bool Progress::terminal_enabled(bool quiet) { return !quiet; }

double Progress::now_s() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_tp_).count();
}

void Progress::advance(std::size_t n) {
  done_.fetch_add(n);
  if (mode_ == ProgressMode::kNone) return;
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  const double now = now_s();
  const double interval = mode_ == ProgressMode::kBar ? 0.1 : options_.line_interval_s;
  if (now - last_draw_s_ < interval) return;
  last_draw_s_ = now;
  draw(false);
}

void Progress::set_total(std::size_t total) { total_.store(total); }

void Progress::set_label(std::string label) {
  std::lock_guard lock(draw_mutex_);
  label_ = std::move(label);
}

void Progress::finish() {
  if (mode_ == ProgressMode::kNone) return;
  std::lock_guard lock(draw_mutex_);
  if (finished_) return;
  finished_ = true;
  // A batch log gets its last line only when it got any: short runs stay silent.
  if (mode_ == ProgressMode::kLines && (!drew_ || drawn_done_ == done_.load())) return;
  draw(true);
}

std::string Progress::status_text(std::size_t done, std::size_t total, double elapsed_s) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const std::string rate_text = fixed(rate, rate < 10 ? 2 : 1) + "/s";
  if (total == 0) return std::to_string(done) + ", " + rate_text;
  const double fraction = static_cast<double>(std::min(done, total)) / static_cast<double>(total);
  std::string s = std::to_string(done) + "/" + std::to_string(total) + " (" +
                  std::to_string(static_cast<int>(100 * fraction)) + " %), " + rate_text;
  if (done >= total) return s + ", done in " + duration_text(elapsed_s);
  if (rate > 0) s += ", ETA " + duration_text(static_cast<double>(total - done) / rate);
  return s;
}

void Progress::draw(bool final_line) {
  const std::size_t done = done_.load();
  const std::size_t total = total_.load();
  const std::string status = status_text(done, total, now_s() - start_s_);
  if (mode_ == ProgressMode::kLines) {
    std::fprintf(options_.out, "fingering: progress: %s %s\n", label_.c_str(), status.c_str());
    drew_ = true;
    drawn_done_ = done;
  } else {
    constexpr int kWidth = 30;
    std::string bar;
    if (total > 0) {
      const int filled = std::min(
          kWidth,
          static_cast<int>(kWidth * static_cast<double>(done) / static_cast<double>(total)));
      bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] ";
    }
    std::fprintf(options_.out, "\r%s %s%s   ", label_.c_str(), bar.c_str(), status.c_str());
    if (final_line) std::fputc('\n', options_.out);
  }
  std::fflush(options_.out);
}

}  // namespace fingering

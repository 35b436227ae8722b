#pragma once
// Progress of long work on stderr, in one of two forms:
//   bar   (a terminal): one line redrawn in place, at most ~10 times a second,
//         "frames [#######.......] 120/500 (24 %), 43.1/s, ETA 8.8 s";
//   lines (a batch job, `> out 2> err`): a whole line every line_interval_s (10 s by default),
//         "fingering: progress: frames 120/500 (24 %), 43.1/s, ETA 8.8 s", and a last line at the
//         end when any was printed (short runs stay silent);
// or nothing (--quiet, or the user's choice). With an unknown total (0: snapshots streaming
// from files) both show the count and the rate, never a fraction or an ETA; set_total() gives
// the total when it becomes known. Safe to advance from many threads.
//
// For a run with several phases (simulate: settling, then the steps), give the total of the
// whole run and advance through all phases, so that the ETA is for the whole run; set_label()
// names the phase being worked on.
//
// **Example**:
//   Progress p("snapshots", 0, Progress::resolve(ProgressMode::kAuto, quiet));
//   while (source.next(frame)) { ...; p.advance(); }
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace fingering {

enum class ProgressMode {
  kAuto,  ///< bar on a terminal, lines otherwise (what resolve() turns into one of the others)
  kBar,
  kLines,
  kNone,
};

/// "auto" | "bar" | "lines" | "none"; InputError naming `what` otherwise.
ProgressMode parse_progress_mode(std::string_view word, std::string_view what);
std::string_view progress_mode_name(ProgressMode mode);

struct ProgressOptions {
  /// Lines mode: seconds between lines (the first comes after one interval).
  double line_interval_s = 10.0;
  /// Where to draw (tests pass a temporary file).
  std::FILE* out = nullptr;  ///< nullptr: stderr
  /// Seconds on a monotonic clock (tests pass their own); empty: std::chrono::steady_clock.
  std::function<double()> clock;
};

class Progress {
 public:
  /// `mode` is used as given, except kAuto, which is resolved for stderr (resolve()).
  Progress(std::string label, std::size_t total, ProgressMode mode, ProgressOptions options = {});
  /// Old form: enabled = false draws nothing; true is kAuto.
  Progress(std::string label, std::size_t total, bool enabled);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  /// The mode to draw in: kNone when quiet; kAuto -> kBar when stderr is a terminal, else
  /// kLines; kBar stays kBar even on a pipe (the user asked for it).
  static ProgressMode resolve(ProgressMode requested, bool quiet);
  /// Whether progress is shown at all for the old constructor: !quiet (the form then follows
  /// from stderr: a bar on a terminal, lines in a batch job).
  static bool terminal_enabled(bool quiet);

  void advance(std::size_t n = 1);
  /// The total once it is known (0: unknown).
  void set_total(std::size_t total);
  void set_label(std::string label);
  void finish();
  std::size_t done() const { return done_.load(); }
  ProgressMode mode() const { return mode_; }

  /// The text of one report (what bar and lines modes print, without "\r" or the bar itself):
  /// "120/500 (24 %), 43.1/s, ETA 8.8 s" or, with total 0, "120, 43.1/s". Exposed for tests.
  static std::string status_text(std::size_t done, std::size_t total, double elapsed_s);

 private:
  double now_s() const;
  void draw(bool final_line);
  std::string label_;
  std::atomic<std::size_t> total_;
  ProgressMode mode_;
  ProgressOptions options_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_tp_;
  double start_s_ = 0;
  double last_draw_s_ = 0;
  std::mutex draw_mutex_;
  bool finished_ = false;
  bool drew_ = false;           // lines mode: a line was printed (then the end gets one too)
  std::size_t drawn_done_ = 0;  // lines mode: the count of the last line
};

}  // namespace fingering

#pragma once
// A one-line progress bar on stderr ("frames 120/500  43.1/s  ETA 8.8 s"), drawn only when
// stderr is a terminal and the user did not ask for --quiet. Safe to advance from many threads;
// redraws at most ~10 times a second.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace fingering {

class Progress {
 public:
  /// enabled = false draws nothing (pipes, --quiet). Use Progress::terminal_enabled(quiet).
  Progress(std::string label, std::size_t total, bool enabled);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  static bool terminal_enabled(bool quiet);
  void advance(std::size_t n = 1);
  void finish();
  std::size_t done() const { return done_.load(); }

 private:
  void draw(bool final_line);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex draw_mutex_;
  bool finished_ = false;
};

}  // namespace fingering

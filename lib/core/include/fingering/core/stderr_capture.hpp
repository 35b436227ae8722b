#pragma once
// Keeps third-party libraries (FFmpeg, libpng, OpenCV, HDF5) from writing to the terminal on
// their own: while a StderrCapture is alive, file descriptor 2 points at an anonymous temporary
// file, and text() returns what was written there, so a caller whose call failed can put that
// text into its one-line InputError, and otherwise drops it.
//
// fd 2 belongs to the whole process, so one capture exists at a time (others wait) and the
// capture covers every thread: wrap only calls that run while nothing of ours writes to stderr
// (a video decode in the reading thread, not a parallel loop that also draws a progress bar).
//
// **Example**:
//   StderrCapture quiet;
//   if (!video.open(path)) throw InputError(path + ": cannot open video" + quiet.suffix());
#include <mutex>
#include <string>

namespace fingering {

class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();  // restores fd 2
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  /// Everything written to fd 2 so far, as one line: lines joined with "; ", blanks and
  /// repeats dropped, at most ~300 characters.
  std::string text() const;
  /// " (<text>)" or "" when nothing was written: for appending to an error message.
  std::string suffix() const;

 private:
  std::unique_lock<std::mutex> lock_;
  int saved_fd_ = -1;  // the real stderr
  int file_fd_ = -1;   // the capture file
};

}  // namespace fingering

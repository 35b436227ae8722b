#pragma once
// Errors with context. InputError is what the edges throw for bad user input (a file, a line, a
// flag); the CLI prints its message on one line and exits with code 2. Internal invariants use
// FINGERING_ASSERT, which records the condition and file:line (a bug, not bad input).
#include <stdexcept>
#include <string>

namespace fingering {

/// Bad input from the user: a file, line or flag that does not hold what was expected.
/// The message must name the place and what was expected, e.g.
/// "frames/frame_07.png: cannot decode image (expected PNG, TIFF, JPEG or BMP)".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] inline void assert_fail(const char* cond,
                                     const char* file,
                                     int line,
                                     const std::string& msg) {
  throw std::logic_error(std::string("internal error: ") + cond + " failed at " + file + ":" +
                         std::to_string(line) + (msg.empty() ? "" : ": " + msg));
}
}  // namespace detail

}  // namespace fingering

#define FINGERING_ASSERT(cond, msg)                                                  \
  do {                                                                               \
    if (!(cond)) ::fingering::detail::assert_fail(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)

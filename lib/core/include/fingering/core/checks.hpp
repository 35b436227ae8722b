#pragma once
// Checks the front ends run on flags before any work starts, each failing with one InputError
// line that names the flag (or the thing) and what would be accepted:
//   - require_in_range: a numeric flag within physically meaningful bounds, with the reason for
//     them ("--fps 1e+308: expected a value in (0, 1e+06] frames/s (...)"). NaN and inf are
//     rejected with the flag's name too.
//   - require_memory_budget: a grid or render that would need more memory than the limit says
//     how much it would need and what the limit is, instead of ending in std::bad_alloc.
//   - check_distinct_outputs: output paths (files and folders) resolved with
//     std::filesystem::weakly_canonical must differ from each other and from the inputs, and
//     each must be creatable/writable, so that nothing is replaced or half-written later.
//
// **Example**:
//   require_in_range(px_per_mm, Range::above(0.0, 1e4), "--px-per-mm",
//                    "pixels per mm of the camera image");
//   require_memory_budget(8.0 * nx * nz, default_memory_limit_bytes(), "the --bin-mm grid");
//   check_distinct_outputs({{"--out", out}, {"--summary", summary}, {"--csv-dir", dir, true}},
//                          {input});
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fingering {

/// round(seconds / dt): a number of time steps, for the setting `name` (a config key). An
/// InputError when the ratio is not finite, is negative, or exceeds 2^53 (the counts a run steps
/// through exactly): `duration_s = 1e300` must not wrap to 0 steps (or below) in std::llround.
std::int64_t step_count(double seconds, double dt, const std::string& name);

/// An interval of accepted values; each end is closed (inclusive) or open.
struct Range {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;

  /// [lo, hi]
  static constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]: e.g. a positive quantity with an upper bound.
  static constexpr Range above(double lo, double hi) { return {lo, hi, true, false}; }
  bool contains(double v) const;
  /// "(0, 10000]"
  std::string text() const;
};

/// Returns `value` if it is finite and inside `range`; otherwise throws InputError
/// "<flag> <value>: expected a value in <range> <unit> (<reason>)", e.g.
/// "--px-per-mm 0: expected a value in (0, 10000] px/mm (image scale of the camera)"; for NaN
/// or inf "a finite value". An empty unit or reason is left out.
double require_in_range(double value,
                        const Range& range,
                        std::string_view flag,
                        std::string_view reason,
                        std::string_view unit = "");
/// Closed interval [lo, hi].
double require_in_range(double value,
                        double lo,
                        double hi,
                        std::string_view flag,
                        std::string_view reason,
                        std::string_view unit = "");
/// Integer flags (counts, sizes, seeds): [lo, hi].
long long require_count_in_range(
    long long value, long long lo, long long hi, std::string_view flag, std::string_view reason);

/// An input path must name a regular file (a symbolic link to one counts): a FIFO given as a
/// config or input blocked the read for ever (issue 23 #9), a device reads without end. Checked
/// by its type before it is opened; InputError "<path>: is a FIFO (named pipe), not a regular
/// file (expected <what>)" otherwise.
void require_regular_file(const std::filesystem::path& path, std::string_view what);

/// The default memory limit for one grid or render: min(8 GiB, half of the physical memory).
/// Half, because the analysis holds other buffers beside the one checked; 8 GiB, because no
/// analysis of the toolkit's inputs needs more and a typo (--bin-mm 1e-6) should fail at once
/// rather than push the machine into swap.
std::uint64_t default_memory_limit_bytes();
/// Physical memory of this machine (0 when unknown).
std::uint64_t physical_memory_bytes();
/// "1.5 GiB", "320 MiB", "12 KiB", "17 B"; 1e20 -> "9.1e+10 GiB".
std::string byte_text(double bytes);

/// Throws InputError "<what> would need <bytes>, more than the memory limit of <limit> (<hint>)"
/// when bytes_needed exceeds limit_bytes (or is NaN/inf: sizes computed in double so that a
/// huge grid cannot overflow first). Pass what as e.g. "--bin-mm 1e-06: the 4e+10 x 4e+10 grid".
void require_memory_budget(double bytes_needed,
                           std::uint64_t limit_bytes,
                           std::string_view what,
                           std::string_view hint = "");

/// Throws InputError "<what> needs <bytes> on the disk of '<folder>', which has <free> free
/// (<hint>)" when the space available to us there (std::filesystem::space) is smaller, or when it
/// cannot be read. For files written straight to disk by a library that cannot recover from a
/// full disk (HDF5 1.10: lib/h5).
void require_free_space(const std::filesystem::path& folder,
                        double bytes_needed,
                        std::string_view what,
                        std::string_view hint = "");

/// One output named by a flag; an empty path means "not requested" and is skipped.
struct OutputPath {
  std::string flag;
  std::filesystem::path path;
  bool is_folder = false;  ///< a folder the command creates (or writes into)
};

/// Resolves every output (weakly_canonical of the absolute path) and throws InputError when
///   - two outputs are the same path ("--summary 'x.h5': same path as --out 'x.h5'"),
///   - an output is one of `inputs` ("--out 'a.h5': is also an input"),
///   - a file output is an existing folder, or a folder output an existing file,
///   - a file's folder does not exist or is not writable, or a folder cannot be created (its
///     nearest existing ancestor is not a writable folder).
/// Does not check for existing files (check_can_write with --force does that).
void check_distinct_outputs(const std::vector<OutputPath>& outputs,
                            const std::vector<std::filesystem::path>& inputs = {});

}  // namespace fingering

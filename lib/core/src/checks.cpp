#include "fingering/core/checks.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::filesystem::path resolved(const std::filesystem::path& p) {
  std::error_code ec;
  auto abs = std::filesystem::absolute(p, ec);
  if (ec) abs = p;
  auto canon = std::filesystem::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : canon;
}

bool writable_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) && ::access(dir.c_str(), W_OK | X_OK) == 0;
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::text() const {
  return std::string(lo_open ? "(" : "[") + number(lo) + ", " + number(hi) + (hi_open ? ")" : "]");
}

double require_in_range(double value,
                        const Range& range,
                        std::string_view flag,
                        std::string_view reason,
                        std::string_view unit) {
  if (range.contains(value)) return value;
  std::string msg = std::string(flag) + " " + number(value) + ": expected ";
  msg += std::isfinite(value) ? "a value" : "a finite value";
  msg += " in " + range.text();
  if (!unit.empty()) msg += " " + std::string(unit);
  if (!reason.empty()) msg += " (" + std::string(reason) + ")";
  throw InputError(msg);
}

double require_in_range(double value,
                        double lo,
                        double hi,
                        std::string_view flag,
                        std::string_view reason,
                        std::string_view unit) {
  return require_in_range(value, Range::closed(lo, hi), flag, reason, unit);
}

long long require_count_in_range(
    long long value, long long lo, long long hi, std::string_view flag, std::string_view reason) {
  if (value >= lo && value <= hi) return value;
  std::string msg = std::string(flag) + " " + std::to_string(value) + ": expected an integer in [" +
                    std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!reason.empty()) msg += " (" + std::string(reason) + ")";
  throw InputError(msg);
}

void require_regular_file(const std::filesystem::path& path, std::string_view what) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);  // follows links
  if (ec || !std::filesystem::exists(st))
    throw InputError(path.string() + ": no such file (expected " + std::string(what) + ")");
  if (std::filesystem::is_regular_file(st)) return;
  const char* kind = std::filesystem::is_directory(st)        ? "a folder"
                     : std::filesystem::is_fifo(st)           ? "a FIFO (named pipe)"
                     : std::filesystem::is_socket(st)         ? "a socket"
                     : std::filesystem::is_character_file(st) ? "a character device"
                     : std::filesystem::is_block_file(st)     ? "a block device"
                                                              : "not a regular file";
  throw InputError(path.string() + ": is " + kind + ", not a regular file (expected " +
                   std::string(what) + ")");
}

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t default_memory_limit_bytes() {
  constexpr std::uint64_t kCap = std::uint64_t{8} << 30;
  const std::uint64_t half = physical_memory_bytes() / 2;
  return half == 0 ? kCap : std::min(kCap, half);
}

std::string byte_text(double bytes) {
  if (!std::isfinite(bytes)) return "an unbounded amount of memory";
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB"};
  int u = 0;
  while (u < 3 && bytes >= 1024.0) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[48];
  if (u == 0) {
    std::snprintf(buf, sizeof buf, "%.0f B", bytes);
  } else {
    std::snprintf(buf, sizeof buf, bytes < 1e4 ? "%.3g %s" : "%.2g %s", bytes, kUnits[u]);
  }
  return buf;
}

void require_memory_budget(double bytes_needed,
                           std::uint64_t limit_bytes,
                           std::string_view what,
                           std::string_view hint) {
  if (std::isfinite(bytes_needed) && bytes_needed <= static_cast<double>(limit_bytes)) return;
  std::string msg = std::string(what) + " would need " + byte_text(bytes_needed) +
                    ", more than the memory limit of " +
                    byte_text(static_cast<double>(limit_bytes)) +
                    " (min(8 GiB, half the physical memory))";
  if (!hint.empty()) msg += "; " + std::string(hint);
  throw InputError(msg);
}

void require_free_space(const std::filesystem::path& folder,
                        double bytes_needed,
                        std::string_view what,
                        std::string_view hint) {
  std::error_code ec;
  const std::filesystem::space_info info = std::filesystem::space(folder, ec);
  if (ec) {
    throw InputError(std::string(what) + ": cannot read the free space of '" + folder.string() +
                     "' (" + ec.message() + ")");
  }
  const double available = static_cast<double>(info.available);
  if (std::isfinite(bytes_needed) && bytes_needed <= available) return;
  std::string msg = std::string(what) + " needs " + byte_text(bytes_needed) + " on the disk of '" +
                    folder.string() + "', which has " + byte_text(available) + " free";
  if (!hint.empty()) msg += " (" + std::string(hint) + ")";
  throw InputError(msg);
}

void check_distinct_outputs(const std::vector<OutputPath>& outputs,
                            const std::vector<std::filesystem::path>& inputs) {
  std::vector<std::pair<std::filesystem::path, const OutputPath*>> seen;
  std::vector<std::filesystem::path> input_paths;
  for (const auto& in : inputs) input_paths.push_back(resolved(in));
  for (const auto& out : outputs) {
    if (out.path.empty()) continue;
    const std::string name = out.flag + " " + quoted(out.path);
    const std::filesystem::path r = resolved(out.path);
    for (const auto& [other, o] : seen) {
      if (other == r) {
        throw InputError(name + ": same path as " + o->flag + " " + quoted(o->path) +
                         " (each output needs its own path)");
      }
    }
    if (std::find(input_paths.begin(), input_paths.end(), r) != input_paths.end()) {
      throw InputError(name + ": is also an input (writing it would replace the input)");
    }
    seen.emplace_back(r, &out);

    std::error_code ec;
    const auto st = std::filesystem::status(r, ec);
    if (out.is_folder) {
      if (std::filesystem::exists(st)) {
        if (!std::filesystem::is_directory(st)) {
          throw InputError(name + ": exists and is not a folder");
        }
        if (!writable_folder(r)) throw InputError(name + ": folder is not writable");
        continue;
      }
      // The folder will be created: its nearest existing ancestor must be a writable folder.
      std::filesystem::path up = r.parent_path();
      while (!up.empty() && !std::filesystem::exists(up, ec) && up != up.parent_path()) {
        up = up.parent_path();
      }
      if (!std::filesystem::is_directory(up, ec)) {
        throw InputError(name + ": cannot create the folder ('" + up.string() +
                         "' is not a folder)");
      }
      if (!writable_folder(up)) {
        throw InputError(name + ": cannot create the folder ('" + up.string() +
                         "' is not writable)");
      }
      continue;
    }
    if (std::filesystem::is_directory(st)) {
      throw InputError(name + ": is a folder, expected a file name");
    }
    const std::filesystem::path parent = r.parent_path();
    if (!std::filesystem::is_directory(parent, ec)) {
      throw InputError(name + ": folder '" + parent.string() + "' does not exist");
    }
    if (!writable_folder(parent)) {
      throw InputError(name + ": folder '" + parent.string() + "' is not writable");
    }
  }
}

std::int64_t step_count(double seconds, double dt, const std::string& name) {
  constexpr double kMaxSteps = 9007199254740992.0;  // 2^53
  const double steps = seconds / dt;
  if (!std::isfinite(steps) || steps < 0 || std::round(steps) > kMaxSteps) {
    throw InputError(name + " = " + number(seconds) + " s is " + number(steps) + " steps of dt = " +
                     number(dt) + " s: expected a finite count of at most 2^53 = 9.0e15 steps");
  }
  return std::llround(steps);
}

}  // namespace fingering

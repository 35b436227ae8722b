#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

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

// True when every name parses as a number: a data row, not a header.
bool parse_double_prefix_ok(const std::vector<std::string>& names, double& v) {
  for (const auto& n : names) {
    try {
      v = parse_double(n, "");
    } catch (const InputError&) {
      return false;
    }
  }
  return true;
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

namespace {

char delimiter_of(const std::string& text) {
  for (const char d : {',', ';', '\t'}) {
    if (text.find(d) != std::string::npos) return d;
  }
  return '\0';
}

std::vector<std::string> split_fields(const std::string& text, char delimiter) {
  std::vector<std::string> out;
  std::size_t a = 0;
  for (;;) {
    const std::size_t b = text.find(delimiter, a);
    std::string field = trimmed(text.substr(a, b == std::string::npos ? b : b - a));
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
      field = field.substr(1, field.size() - 2);
    }
    out.push_back(field);
    if (b == std::string::npos) return out;
    a = b + 1;
  }
}

std::string lower_case(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The unit a column name gives its times ("time_ms" -> 1e-3 s); 1 (s) without a suffix.
double unit_of_column(const std::string& name) {
  const std::string n = lower_case(name);
  const std::pair<const char*, double> suffixes[] = {
      {"_ms", 1e-3}, {"_us", 1e-6}, {"_ns", 1e-9}, {"_s", 1.0}};
  for (const auto& [suffix, unit] : suffixes) {
    const std::string sfx(suffix);
    if (n.size() > sfx.size() && n.compare(n.size() - sfx.size(), sfx.size(), sfx) == 0)
      return unit;
  }
  return 1.0;
}

// A column that names a time by itself: time, t, timestamp, each alone or with a unit suffix.
bool is_time_name(const std::string& name) {
  std::string n = lower_case(name);
  for (const char* suffix : {"_ms", "_us", "_ns", "_s"}) {
    const std::string sfx(suffix);
    if (n.size() > sfx.size() && n.compare(n.size() - sfx.size(), sfx.size(), sfx) == 0) {
      n.resize(n.size() - sfx.size());
      break;
    }
  }
  return n == "time" || n == "t" || n == "timestamp";
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

FrameClock FrameClock::from_csv(const std::filesystem::path& csv, const std::string& column) {
  std::ifstream in(csv);
  if (!in) throw InputError(csv.string() + ": cannot open timestamp file");
  FrameClock clock;
  clock.csv_ = csv;
  std::string line;
  std::size_t line_no = 0;
  bool seen_content = false;
  // Set by a header with several columns: which field holds the time, and its unit.
  char delimiter = '\0';
  std::size_t fields = 1, time_field = 0;
  double unit_s = 1.0;
  std::string time_name;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string text = trimmed(line);
    if (text.empty()) continue;
    const std::string where = csv.string() + ":" + std::to_string(line_no);
    if (!seen_content) {
      seen_content = true;
      delimiter = delimiter_of(text);
      const std::vector<std::string> names =
          delimiter ? split_fields(text, delimiter) : std::vector<std::string>{text};
      double probe = 0.0;
      const bool header = !parse_double_prefix_ok(names, probe);
      if (delimiter || !column.empty()) {
        // A table: the header names the columns, one of which is the time.
        if (!header) {
          throw InputError(where + ": " + std::to_string(names.size()) +
                           " columns but no header row naming them (expected e.g. "
                           "'frame,time_s' first)");
        }
        std::vector<std::size_t> candidates;
        for (std::size_t k = 0; k < names.size(); ++k) {
          if (column.empty() ? is_time_name(names[k]) : names[k] == column) {
            candidates.push_back(k);
          }
        }
        if (candidates.size() != 1) {
          throw InputError(
              where + ": " +
              (column.empty()
                   ? (candidates.empty() ? std::string("no time column")
                                         : std::string("several time columns")) +
                         " in the header (" + join(names) +
                         "; expected one named time, t or timestamp, with an optional unit "
                         "suffix _s, _ms, _us or _ns)"
                   : "no column '" + column + "' in the header (" + join(names) + ")"));
        }
        fields = names.size();
        time_field = candidates[0];
        time_name = names[time_field];
        unit_s = unit_of_column(time_name);
        if (!delimiter) delimiter = ',';  // a one-column header given by name
        continue;
      }
      // One column: the first line may be a header (e.g. "time_s").
      if (header) {
        unit_s = unit_of_column(text);
        continue;
      }
    }
    std::string token = text;
    if (fields > 1) {
      const std::vector<std::string> values = split_fields(text, delimiter);
      if (values.size() != fields) {
        throw InputError(where + ": expected " + std::to_string(fields) +
                         " fields like the header, got " + std::to_string(values.size()));
      }
      token = values[time_field];
    } else if (delimiter_of(text) != '\0' && time_name.empty()) {
      throw InputError(where + ": expected one time in s per line, got '" + text + "'");
    }
    double t = 0.0;
    try {
      t = parse_double(token, where);
    } catch (const InputError&) {
      throw InputError(
          where + ": expected a time" +
          (time_name.empty() ? std::string(" in s") : " in column '" + time_name + "'") +
          ", got '" + token + "'");
    }
    t *= unit_s;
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

#include "fingering/core/parse.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = s.find(sep, start);
    parts.push_back(s.substr(start, pos == std::string_view::npos ? pos : pos - start));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return parts;
}

}  // namespace

double parse_double(std::string_view text, std::string_view what) {
  const std::string_view t = trim(text);
  double value = 0.0;
  // from_chars does not accept a leading '+'; users write "+1e-3" now and then.
  const std::string_view digits = (!t.empty() && t.front() == '+') ? t.substr(1) : t;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (t.empty() || ec != std::errc() || ptr != digits.data() + digits.size() ||
      !std::isfinite(value)) {
    throw InputError(std::string(what) + ": expected a finite number, got '" + std::string(text) +
                     "'");
  }
  return value;
}

std::vector<double> parse_double_list(std::string_view text, std::string_view what) {
  std::vector<double> values;
  for (std::string_view part : split(text, ',')) values.push_back(parse_double(part, what));
  return values;
}

std::vector<double> parse_range(std::string_view text, std::string_view what) {
  const auto parts = split(text, ':');
  if (parts.size() != 3) {
    throw InputError(std::string(what) + ": expected MIN:MAX:COUNT, got '" + std::string(text) +
                     "'");
  }
  const double lo = parse_double(parts[0], what);
  const double hi = parse_double(parts[1], what);
  const double count_d = parse_double(parts[2], what);
  if (count_d < 1 || count_d != std::floor(count_d) || count_d > 1e7 || hi < lo) {
    throw InputError(std::string(what) + ": expected MIN <= MAX and an integer COUNT >= 1, got '" +
                     std::string(text) + "'");
  }
  const auto count = static_cast<std::size_t>(count_d);
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    values[i] =
        count == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(count - 1);
  }
  return values;
}

std::vector<long> parse_int_list(std::string_view text, std::size_t count, std::string_view what) {
  const auto parts = split(text, ',');
  std::vector<long> values;
  for (std::string_view part : parts) {
    const std::string_view t = trim(part);
    long v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
      throw InputError(std::string(what) + ": expected " + std::to_string(count) +
                       " comma-separated integers, got '" + std::string(text) + "'");
    }
    values.push_back(v);
  }
  if (values.size() != count) {
    throw InputError(std::string(what) + ": expected " + std::to_string(count) +
                     " comma-separated integers, got '" + std::string(text) + "'");
  }
  return values;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string one_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\r') {
      out += "\\r";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace fingering

#pragma once
// Private: a line reader over large blocks of a file, and the number scanners the text readers
// share. Lines are string_views into the block buffer, valid until the next call to next(); the
// buffer grows only for a line longer than a block, so memory stays at one block per reader.
// Numbers are parsed with std::from_chars (no locale, no iostream), which is what makes the dump
// readers run at hundreds of MB/s on one core.
//
// Compression is recognised by content (the first bytes), never by the file name: gzip
// (1f 8b, also several concatenated members, as `cat a.gz b.gz` makes) through zlib, zstd
// (28 b5 2f fd) through libzstd; anything else is read as it is. Corrupt or truncated compressed
// data is an InputError naming the file.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering::particles::detail {

enum class Compression { kNone, kGzip, kZstd };

/// What the first bytes of a file say (kNone also for a file shorter than a magic number).
Compression compression_of(const std::filesystem::path& path);

/// "gzip", "zstd" or "" (none).
std::string_view compression_name(Compression c);

/// Bytes of the file as they are read (decompressed), one read() at a time; throws InputError
/// naming the file for a read error and for corrupt or truncated compressed data.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Up to `n` bytes into `dst`; 0 only at the end of the (decompressed) data.
  virtual std::size_t read(char* dst, std::size_t n) = 0;
};

/// Opens `path` with the decoder its first bytes ask for.
std::unique_ptr<ByteSource> open_bytes(const std::filesystem::path& path);

/// Up to `max` leading bytes of the decompressed content (what format detection looks at).
std::string read_prefix(const std::filesystem::path& path, std::size_t max);

class LineReader {
 public:
  static constexpr std::size_t kDefaultBlock = std::size_t{1} << 22;  // 4 MiB

  explicit LineReader(const std::filesystem::path& path, std::size_t block = kDefaultBlock);
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Next line without its '\n' (and without a trailing '\r'); false at end of file.
  bool next(std::string_view& line);
  /// Makes the next call to next() return the last line again (one line of look-ahead).
  void unread();
  /// 1-based number of the line returned last (0 before the first).
  std::int64_t line_number() const { return line_; }
  const std::string& path() const { return path_; }
  /// An upper bound on the bytes the decompressed content can hold (the file size for a plain
  /// file; the size times the format's largest expansion for a compressed one): what header
  /// counts are checked against before memory is allocated for them.
  std::uintmax_t size_bound() const { return size_bound_; }
  /// "<path>:<line>" of the line returned last.
  std::string where() const { return where(line_); }
  std::string where(std::int64_t line) const { return path_ + ":" + std::to_string(line); }
  [[noreturn]] void fail(const std::string& what) const { fail_at(line_, what); }
  [[noreturn]] void fail_at(std::int64_t line, const std::string& what) const {
    throw InputError(where(line) + ": " + what);
  }

 private:
  bool refill();  // moves the unread tail to the front and reads more; false at EOF

  std::unique_ptr<ByteSource> source_;
  std::string path_;
  std::uintmax_t size_bound_ = 0;
  std::vector<char> buf_;
  std::size_t block_;
  std::size_t pos_ = 0;         // start of unread data
  std::size_t end_ = 0;         // end of valid data
  std::size_t last_start_ = 0;  // start of the line returned last (for unread)
  std::int64_t line_ = 0;
  bool eof_ = false;
  bool unread_ = false;
};

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits on blanks (spaces, tabs).
std::vector<std::string_view> split(std::string_view s);

/// Shortens a token for an error message.
std::string quote(std::string_view token);

/// Fast path for the decimal tokens dumps are made of ("-3.54636e-06"): at most 19 digits whose
/// value fits 2^53, and a decimal exponent within +-22. Then mantissa and 10^|e| are exact
/// doubles and one multiplication or division rounds correctly (Clinger 1990), so the result is
/// the same as std::from_chars gives, several times faster. Parses a number at the start of
/// [p, e) and returns the end of it, or nullptr where the fast path does not apply (then use
/// scan_double on the whole token). The value is always finite.
inline const char* parse_double_prefix(const char* p, const char* e, double& value) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const bool negative = p < e && *p == '-';
  if (negative) ++p;
  std::uint64_t m = 0;
  int digits = 0;
  int exp10 = 0;
  while (p < e && static_cast<unsigned>(*p - '0') < 10u) {
    m = m * 10 + static_cast<unsigned>(*p - '0');
    ++digits;
    ++p;
  }
  if (p < e && *p == '.') {
    ++p;
    while (p < e && static_cast<unsigned>(*p - '0') < 10u) {
      m = m * 10 + static_cast<unsigned>(*p - '0');
      ++digits;
      --exp10;
      ++p;
    }
  }
  if (digits == 0 || digits > 19) return nullptr;
  if (p < e && (*p == 'e' || *p == 'E')) {
    ++p;
    bool eneg = false;
    if (p < e && (*p == '-' || *p == '+')) {
      eneg = *p == '-';
      ++p;
    }
    int ev = 0;
    int ed = 0;
    while (p < e && static_cast<unsigned>(*p - '0') < 10u) {
      if (ev < 100000) ev = ev * 10 + (*p - '0');
      ++ed;
      ++p;
    }
    if (ed == 0) return nullptr;
    exp10 += eneg ? -ev : ev;
  }
  if (m > (std::uint64_t{1} << 53) || exp10 < -22 || exp10 > 22) return nullptr;
  double v = static_cast<double>(m);
  v = exp10 < 0 ? v / kPow10[-exp10] : v * kPow10[exp10];
  value = negative ? -v : v;
  return p;
}

/// Parses a whole token as a double; false if it is not a number. Non-finite values ("nan",
/// "inf") parse, so that the caller can name them precisely.
inline bool scan_double(const char* first, const char* last, double& value) {
  if (parse_double_prefix(first, last, value) == last) return true;
  auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

/// Integer token; accepts "12", and also "12.0" or "1.2e+03" when the value is integral
/// (dump local prints ids through "%g").
bool scan_int64(const char* first, const char* last, std::int64_t& value);

/// True for an id token in exponent form at or above 1e6 ("1.23457e+06"): "%g" kept only six
/// significant digits, so the id cannot be recovered.
inline bool id_lost_digits(std::string_view token, std::int64_t value) {
  return (value >= 1000000 || value <= -1000000) && token.find_first_of("eE") != token.npos;
}

}  // namespace fingering::particles::detail

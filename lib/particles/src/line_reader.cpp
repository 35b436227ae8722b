#include "line_reader.hpp"

#include <cerrno>
#include <cstring>

namespace fingering::particles::detail {

LineReader::LineReader(const std::filesystem::path& path, std::size_t block)
    : path_(path.string()), block_(block < 4096 ? 4096 : block) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path_ + ": is a folder, expected a dump file");
  }
  file_.reset(std::fopen(path_.c_str(), "rb"));
  if (!file_) {
    throw InputError(path_ + ": cannot open (" + std::strerror(errno) + ")");
  }
  // We do our own blocking; stdio's buffer would only add a copy.
  std::setvbuf(file_.get(), nullptr, _IONBF, 0);
  buf_.resize(block_);
}

bool LineReader::refill() {
  if (eof_) return false;
  // Keep the unread tail; grow the buffer only when the tail fills most of it (a huge line).
  const std::size_t tail = end_ - pos_;
  if (pos_ > 0 && tail > 0) std::memmove(buf_.data(), buf_.data() + pos_, tail);
  last_start_ = last_start_ >= pos_ ? last_start_ - pos_ : 0;
  pos_ = 0;
  end_ = tail;
  if (buf_.size() - end_ < block_ / 2) buf_.resize(buf_.size() + block_);
  const std::size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, file_.get());
  if (got == 0) {
    if (std::ferror(file_.get())) {
      throw InputError(path_ + ": read error (" + std::strerror(errno) + ")");
    }
    eof_ = true;
    return false;
  }
  end_ += got;
  return true;
}

bool LineReader::next(std::string_view& line) {
  if (unread_) {
    unread_ = false;
    pos_ = last_start_;
    --line_;
  }
  for (;;) {
    const char* start = buf_.data() + pos_;
    const void* nl = std::memchr(start, '\n', end_ - pos_);
    if (nl != nullptr) {
      const char* stop = static_cast<const char*>(nl);
      last_start_ = pos_;
      pos_ = static_cast<std::size_t>(stop - buf_.data()) + 1;
      std::size_t len = static_cast<std::size_t>(stop - start);
      if (len > 0 && start[len - 1] == '\r') --len;
      line = std::string_view(start, len);
      ++line_;
      return true;
    }
    if (!refill()) {
      if (pos_ == end_) return false;
      // Last line without a final newline.
      last_start_ = pos_;
      const char* s = buf_.data() + pos_;
      std::size_t len = end_ - pos_;
      pos_ = end_;
      if (len > 0 && s[len - 1] == '\r') --len;
      line = std::string_view(s, len);
      ++line_;
      return true;
    }
  }
}

void LineReader::unread() { unread_ = true; }

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_blank(s[i])) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !is_blank(s[j])) ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string t(token.substr(0, kMax));
  if (token.size() > kMax) t += "...";
  return "'" + t + "'";
}

bool scan_int64(const char* first, const char* last, std::int64_t& value) {
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc() && ptr == last) return true;
  double d = 0.0;
  if (!scan_double(first, last, d) || !std::isfinite(d)) return false;
  // Integral and exactly representable (2^53).
  if (d != std::floor(d) || std::fabs(d) > 9007199254740992.0) return false;
  value = static_cast<std::int64_t>(d);
  return true;
}

}  // namespace fingering::particles::detail

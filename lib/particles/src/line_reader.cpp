#include "line_reader.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

namespace fingering::particles::detail {

namespace {

constexpr unsigned char kGzipMagic[] = {0x1f, 0x8b};
constexpr unsigned char kZstdMagic[] = {0x28, 0xb5, 0x2f, 0xfd};
// Largest expansion of each format, for size_bound(): deflate's is 1032:1 (RFC 1951, 258-byte
// matches of 2 bits); a zstd RLE block of 128 KiB is described in 4 bytes (32768:1).
constexpr std::uintmax_t kGzipMaxRatio = 1032;
constexpr std::uintmax_t kZstdMaxRatio = 32768;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// The raw bytes of a file; the first few were read already to sniff the format and are handed
// out first, so that nothing needs to seek (a named pipe works too).
class RawFile {
 public:
  RawFile(File f, std::string path) : file_(std::move(f)), path_(std::move(path)) {
    // We do our own blocking; stdio's buffer would only add a copy.
    std::setvbuf(file_.get(), nullptr, _IONBF, 0);
    head_len_ = read_file(head_, sizeof head_);
  }
  const unsigned char* head() const { return head_; }
  std::size_t head_len() const { return head_len_; }
  const std::string& path() const { return path_; }

  std::size_t read(char* dst, std::size_t n) {
    std::size_t got = 0;
    if (head_pos_ < head_len_) {
      got = std::min(n, head_len_ - head_pos_);
      std::memcpy(dst, head_ + head_pos_, got);
      head_pos_ += got;
      if (got == n) return got;
    }
    return got + read_file(reinterpret_cast<unsigned char*>(dst) + got, n - got);
  }

 private:
  std::size_t read_file(unsigned char* dst, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
      const std::size_t k = std::fread(dst + got, 1, n - got, file_.get());
      if (k == 0) {
        if (std::ferror(file_.get())) {
          throw InputError(path_ + ": read error (" + std::strerror(errno) + ")");
        }
        break;
      }
      got += k;
    }
    return got;
  }

  File file_;
  std::string path_;
  unsigned char head_[4] = {};
  std::size_t head_len_ = 0;
  std::size_t head_pos_ = 0;
};

Compression sniff(const unsigned char* head, std::size_t len) {
  if (len >= 2 && std::memcmp(head, kGzipMagic, 2) == 0) return Compression::kGzip;
  if (len >= 4 && std::memcmp(head, kZstdMagic, 4) == 0) return Compression::kZstd;
  return Compression::kNone;
}

class PlainSource final : public ByteSource {
 public:
  explicit PlainSource(RawFile raw) : raw_(std::move(raw)) {}
  std::size_t read(char* dst, std::size_t n) override { return raw_.read(dst, n); }

 private:
  RawFile raw_;
};

constexpr std::size_t kCompressedChunk = std::size_t{1} << 18;

class GzipSource final : public ByteSource {
 public:
  explicit GzipSource(RawFile raw) : raw_(std::move(raw)), in_(kCompressedChunk) {
    // 15 + 16: a gzip wrapper (header and CRC-32 trailer are checked by zlib).
    if (inflateInit2(&z_, 15 + 16) != Z_OK) throw InputError(raw_.path() + ": cannot start zlib");
  }
  ~GzipSource() override { inflateEnd(&z_); }
  GzipSource(const GzipSource&) = delete;
  GzipSource& operator=(const GzipSource&) = delete;

  std::size_t read(char* dst, std::size_t n) override {
    z_.next_out = reinterpret_cast<Bytef*>(dst);
    z_.avail_out = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    const uInt want = z_.avail_out;
    while (z_.avail_out == want) {
      if (z_.avail_in == 0 && !eof_) {
        const std::size_t got = raw_.read(in_.data(), in_.size());
        if (got == 0) eof_ = true;
        z_.next_in = reinterpret_cast<Bytef*>(in_.data());
        z_.avail_in = static_cast<uInt>(got);
      }
      if (z_.avail_in == 0 && eof_) {
        if (!member_ended_) {
          throw InputError(raw_.path() +
                           ": truncated gzip data (the file ends inside the compressed stream)");
        }
        break;
      }
      if (member_ended_) {
        // Another gzip member follows (concatenated .gz files are one stream to gunzip).
        inflateReset(&z_);
        member_ended_ = false;
      }
      const int rc = inflate(&z_, Z_NO_FLUSH);
      if (rc == Z_STREAM_END) {
        member_ended_ = true;
      } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
        throw InputError(raw_.path() + ": corrupt gzip data (" +
                         (z_.msg != nullptr ? z_.msg : "zlib error " + std::to_string(rc)) + ")");
      }
    }
    return want - z_.avail_out;
  }

 private:
  RawFile raw_;
  std::vector<char> in_;
  z_stream z_{};
  bool eof_ = false;
  bool member_ended_ = false;
};

class ZstdSource final : public ByteSource {
 public:
  explicit ZstdSource(RawFile raw)
      : raw_(std::move(raw)), in_(ZSTD_DStreamInSize()), stream_(ZSTD_createDStream()) {
    if (stream_ == nullptr) throw InputError(raw_.path() + ": cannot start zstd");
    ZSTD_initDStream(stream_);
  }
  ~ZstdSource() override { ZSTD_freeDStream(stream_); }
  ZstdSource(const ZstdSource&) = delete;
  ZstdSource& operator=(const ZstdSource&) = delete;

  std::size_t read(char* dst, std::size_t n) override {
    ZSTD_outBuffer out{dst, n, 0};
    while (out.pos == 0) {
      if (input_.pos == input_.size && !eof_) {
        const std::size_t got = raw_.read(in_.data(), in_.size());
        if (got == 0) eof_ = true;
        input_ = ZSTD_inBuffer{in_.data(), got, 0};
      }
      if (input_.pos == input_.size && eof_) {
        // 0 from the last call: a frame ended and everything was flushed.
        if (pending_ != 0) {
          throw InputError(raw_.path() +
                           ": truncated zstd data (the file ends inside the compressed stream)");
        }
        break;
      }
      pending_ = ZSTD_decompressStream(stream_, &out, &input_);
      if (ZSTD_isError(pending_)) {
        throw InputError(raw_.path() + ": corrupt zstd data (" + ZSTD_getErrorName(pending_) + ")");
      }
    }
    return out.pos;
  }

 private:
  RawFile raw_;
  std::vector<char> in_;
  ZSTD_DStream* stream_;
  ZSTD_inBuffer input_{nullptr, 0, 0};
  std::size_t pending_ = 0;
  bool eof_ = false;
};

RawFile open_raw(const std::filesystem::path& path) {
  const std::string p = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(p + ": is a folder, expected a dump file");
  }
  File f(std::fopen(p.c_str(), "rb"));
  if (!f) throw InputError(p + ": cannot open (" + std::strerror(errno) + ")");
  return RawFile(std::move(f), p);
}

std::unique_ptr<ByteSource> make_source(RawFile raw, Compression c) {
  switch (c) {
    case Compression::kGzip:
      return std::make_unique<GzipSource>(std::move(raw));
    case Compression::kZstd:
      return std::make_unique<ZstdSource>(std::move(raw));
    case Compression::kNone:
      break;
  }
  return std::make_unique<PlainSource>(std::move(raw));
}

}  // namespace

Compression compression_of(const std::filesystem::path& path) {
  const RawFile raw = open_raw(path);
  return sniff(raw.head(), raw.head_len());
}

std::string_view compression_name(Compression c) {
  switch (c) {
    case Compression::kGzip:
      return "gzip";
    case Compression::kZstd:
      return "zstd";
    case Compression::kNone:
      break;
  }
  return "";
}

std::unique_ptr<ByteSource> open_bytes(const std::filesystem::path& path) {
  RawFile raw = open_raw(path);
  const Compression c = sniff(raw.head(), raw.head_len());
  return make_source(std::move(raw), c);
}

std::string read_prefix(const std::filesystem::path& path, std::size_t max) {
  const auto source = open_bytes(path);
  std::string out(max, '\0');
  std::size_t got = 0;
  while (got < max) {
    const std::size_t k = source->read(out.data() + got, max - got);
    if (k == 0) break;
    got += k;
  }
  out.resize(got);
  return out;
}

LineReader::LineReader(const std::filesystem::path& path, std::size_t block)
    : path_(path.string()), block_(block < 4096 ? 4096 : block) {
  RawFile raw = open_raw(path);
  const Compression c = sniff(raw.head(), raw.head_len());
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  const std::uintmax_t ratio = c == Compression::kGzip   ? kGzipMaxRatio
                               : c == Compression::kZstd ? kZstdMaxRatio
                                                         : 1;
  size_bound_ = ec || bytes > std::numeric_limits<std::uintmax_t>::max() / ratio
                    ? std::numeric_limits<std::uintmax_t>::max()
                    : bytes * ratio;
  source_ = make_source(std::move(raw), c);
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
  const std::size_t got = source_->read(buf_.data() + end_, buf_.size() - end_);
  if (got == 0) {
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

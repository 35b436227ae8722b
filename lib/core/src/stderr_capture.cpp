#include "fingering/core/stderr_capture.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

namespace fingering {
namespace {

std::mutex& capture_mutex() {
  static std::mutex m;  // fd 2 is process-wide, so is the lock that guards redirecting it
  return m;
}

int anonymous_file() {
  // O_TMPFILE: no name, removed by the kernel when closed; fall back to mkstemp + unlink.
#ifdef O_TMPFILE
  const char* dir = std::getenv("TMPDIR");
  for (const char* d : {dir, "/tmp"}) {
    if (d == nullptr || *d == '\0') continue;
    const int fd = ::open(d, O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd >= 0) return fd;
  }
#endif
  char name[] = "/tmp/fingering-stderr-XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd >= 0) ::unlink(name);
  return fd;
}

}  // namespace

StderrCapture::StderrCapture() : lock_(capture_mutex()) {
  std::fflush(stderr);
  file_fd_ = anonymous_file();
  if (file_fd_ < 0) return;  // cannot capture: leave stderr as it is
  saved_fd_ = ::dup(STDERR_FILENO);
  if (saved_fd_ < 0 || ::dup2(file_fd_, STDERR_FILENO) < 0) {
    if (saved_fd_ >= 0) ::close(saved_fd_);
    ::close(file_fd_);
    saved_fd_ = file_fd_ = -1;
  }
}

StderrCapture::~StderrCapture() {
  if (saved_fd_ >= 0) {
    std::fflush(stderr);
    ::dup2(saved_fd_, STDERR_FILENO);
    ::close(saved_fd_);
  }
  if (file_fd_ >= 0) ::close(file_fd_);
}

std::string StderrCapture::text() const {
  if (file_fd_ < 0) return {};
  std::fflush(stderr);
  std::string raw;
  char buf[4096];
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::pread(file_fd_, buf, sizeof buf, at);
    if (n <= 0) break;
    raw.append(buf, static_cast<std::size_t>(n));
    at += n;
    if (raw.size() > 64 * 1024) break;  // enough for one line
  }
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < raw.size()) {
    std::size_t end = raw.find_first_of("\r\n", start);
    if (end == std::string::npos) end = raw.size();
    std::string_view line(raw.data() + start, end - start);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (!line.empty()) {
      bool seen = false;
      for (const auto& l : lines) seen = seen || l == line;
      if (!seen) lines.emplace_back(line);
    }
    start = end + 1;
  }
  std::string out;
  for (const auto& l : lines) {
    if (!out.empty()) out += "; ";
    out += l;
    if (out.size() > 300) {
      out.resize(297);
      out += "...";
      break;
    }
  }
  return out;
}

std::string StderrCapture::suffix() const {
  const std::string t = text();
  return t.empty() ? std::string() : " (" + t + ")";
}

}  // namespace fingering

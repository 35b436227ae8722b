#include "fingering/core/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <stdlib.h>  // mkdtemp
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <system_error>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

// ---------------------------------------------------------------- signal-time registry
// The one piece of global state in core, because a signal handler can reach nothing else: a
// fixed table of the temporary paths of live AtomicOutputs. The handler may only use
// async-signal-safe calls (unlink, sigaction, raise), so the table holds plain char arrays and
// each slot's state is a lock-free atomic: 0 free, 1 being filled or emptied, 2 live.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};
  bool folder = false;  // a TempFolder: its files (one level) and then itself
  char path[kPathMax];
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

// Removes the files of a folder (one level: what TempFolder holds) and the folder, with raw
// system calls only (open, getdents64, unlinkat, close, rmdir): callable from a signal handler.
void remove_flat_folder(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buffer[4096];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        // struct linux_dirent64: d_ino (8), d_off (8), d_reclen (2), d_type (1), d_name.
        unsigned short reclen = 0;
        std::memcpy(&reclen, buffer + off + 16, sizeof reclen);
        const char* name = buffer + off + 19;
        if (!(name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0')))) {
          ::unlinkat(fd, name, 0);
        }
        off += reclen;
      }
    }
    ::close(fd);
  }
  ::rmdir(path);
}

// The line printed when SIGINT/SIGTERM ends the process (set_interrupt_note): written whole
// before the handler is armed with it, then only read, by the handler.
constexpr std::size_t kNoteMax = 2048;
char g_note[kNoteMax];
std::atomic<std::size_t> g_note_size{0};

extern "C" void on_terminating_signal(int sig) {
  if (const std::size_t n = g_note_size.load(std::memory_order_acquire); n > 0) {
    (void)!::write(STDERR_FILENO, g_note, n);
  }
  for (auto& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) != 2) continue;
    if (s.folder) {
      remove_flat_folder(s.path);
    } else {
      ::unlink(s.path);
    }
  }
  // SA_RESETHAND already restored the default action; re-raise so that the exit status says
  // which signal ended the process (the signal is blocked until this handler returns).
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

int register_temp(const std::filesystem::path& p, bool folder = false) {
  remove_temp_files_on_signal();
  const std::string& s = p.native();
  if (s.size() >= kPathMax) return -1;  // not covered; the destructor still removes it
  for (int k = 0; k < kSlots; ++k) {
    int expected = 0;
    if (g_slots[k].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::memcpy(g_slots[k].path, s.c_str(), s.size() + 1);
      g_slots[k].folder = folder;
      g_slots[k].state.store(2, std::memory_order_release);
      return k;
    }
  }
  return -1;  // more than kSlots outputs at once: the extra ones are not covered
}

void unregister_temp(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

std::string os_error(int err) { return std::strerror(err); }

}  // namespace

void remove_temp_files_on_signal() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = on_terminating_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(sig, &sa, nullptr);
  }
}

void set_interrupt_note(const std::string& text) {
  remove_temp_files_on_signal();
  g_note_size.store(0, std::memory_order_release);  // not armed while it is rewritten
  if (text.empty()) return;
  const std::string line = "fingering: interrupted: " + text + "\n";
  const std::size_t n = std::min(line.size(), kNoteMax);
  std::memcpy(g_note, line.data(), n);
  if (n == kNoteMax) g_note[n - 1] = '\n';
  g_note_size.store(n, std::memory_order_release);
}

void check_can_write(const std::filesystem::path& target,
                     bool force,
                     const std::string& flag,
                     const std::string& force_name) {
  std::error_code ec;
  if (std::filesystem::exists(target, ec) && !force) {
    throw InputError(flag + ": '" + target.string() + "' exists; pass " + force_name +
                     " to overwrite it");
  }
  const auto parent = target.has_parent_path() ? target.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, ec)) {
    throw InputError(flag + ": folder '" + parent.string() + "' does not exist");
  }
}

AtomicOutput::AtomicOutput(std::filesystem::path target) : target_(std::move(target)) {
  static std::atomic<unsigned> counter{0};
  const auto parent = target_.has_parent_path() ? target_.parent_path() : ".";
  temp_ = parent / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                    std::to_string(counter.fetch_add(1)));
  slot_ = register_temp(temp_);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
  unregister_temp(slot_);
}

void AtomicOutput::create() {
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(target_.string() + ": cannot create (" + os_error(errno) + ")");
  ::close(fd);
}

void AtomicOutput::write_all(const void* data, std::size_t size) {
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(target_.string() + ": cannot create (" + os_error(errno) + ")");
  const auto* p = static_cast<const char*>(data);
  std::size_t left = size;
  int err = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      err = errno;
      break;
    }
    if (n == 0) {  // no progress and no error: treat as a full disk rather than spin
      err = ENOSPC;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // close() can be the first to report a failed write-back (NFS, quotas).
  if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
  if (err != 0) throw InputError(target_.string() + ": cannot write (" + os_error(err) + ")");
}

void AtomicOutput::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    throw InputError(target_.string() + ": cannot write (" + ec.message() + ")");
  }
  committed_ = true;
  unregister_temp(slot_);
  slot_ = -1;
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  AtomicOutput out(target);
  out.write_all(text.data(), text.size());
  out.commit();
}

TempFolder::TempFolder(const std::filesystem::path& target) {
  const auto parent = target.has_parent_path() ? target.parent_path() : ".";
  std::string name = (parent / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  if (::mkdtemp(name.data()) == nullptr) {
    throw InputError(target.string() + ": cannot create a folder beside it (" + os_error(errno) +
                     ")");
  }
  path_ = name;
  slot_ = register_temp(path_, true);
}

TempFolder::~TempFolder() {
  unregister_temp(slot_);
  std::error_code ec;
  if (!path_.empty()) std::filesystem::remove_all(path_, ec);
}

void TempFolder::release() {
  unregister_temp(slot_);
  slot_ = -1;
  path_.clear();
}

}  // namespace fingering

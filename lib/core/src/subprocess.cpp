#include "fingering/core/subprocess.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdlib>

namespace fingering {
namespace {

// The running child, for the signal handler (which can reach nothing else; the one piece of
// process-wide state here, and only while a child runs).
volatile std::sig_atomic_t g_child_pid = 0;
volatile std::sig_atomic_t g_forwarded = 0;  // the last signal passed on, 0 for none

// The child always gets SIGTERM, whatever we received: Python's default SIGTERM ends it
// silently, while a SIGINT that lands before the script installed its handlers (during
// start-up imports) would print a KeyboardInterrupt traceback. The exit code still follows the
// signal we received (128 + it).
extern "C" void forward_signal(int sig) {
  g_forwarded = sig;
  const pid_t pid = static_cast<pid_t>(g_child_pid);
  if (pid > 0) kill(pid, SIGTERM);  // async-signal-safe
}

// While alive: SIGINT, SIGTERM and SIGHUP sent to `fingering report` go to the Python child,
// which cleans up its temporary folder and exits 130/143; then we return its exit code. The
// child runs in its own process group, so Ctrl-C in a terminal reaches it once (through us), not
// twice. Restores the previous handlers.
class ForwardSignals {
 public:
  ForwardSignals() {
    g_forwarded = 0;
    struct sigaction sa {};
    sa.sa_handler = forward_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &sa, &old_[i]);
  }
  ForwardSignals(const ForwardSignals&) = delete;
  ForwardSignals& operator=(const ForwardSignals&) = delete;
  ~ForwardSignals() {
    g_child_pid = 0;
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &old_[i], nullptr);
  }

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> old_{};
};

// argv[0] as execv needs it: itself when it names a path, else the first executable file of that
// name on PATH (what posix_spawnp and the shell do). Resolved in the parent, because between fork
// and exec only async-signal-safe calls are allowed.
std::string resolve_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  for (;;) {
    const std::size_t colon = dirs.find(':', begin);
    const std::string dir =
        dirs.substr(begin, colon == std::string::npos ? std::string::npos : colon - begin);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string::npos) return name;  // not found: execv fails with ENOENT
    begin = colon + 1;
  }
}

// In the child, between fork and exec: async-signal-safe calls only. Reports a failed exec
// through `error_fd` (close-on-exec, so the parent reads EOF when the exec succeeded).
[[noreturn]] void exec_child(const char* program,
                             char* const* argv,
                             const sigset_t& mask,
                             pid_t parent,
                             int out_fd,
                             bool merge_stderr,
                             int error_fd) {
  setpgid(0, 0);  // its own process group: Ctrl-C reaches it once, through us
  // Dies with its parent, even when the parent is killed with SIGKILL and cannot forward
  // anything (SIGTERM: the report scripts then remove their temporary folder).
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
  if (out_fd >= 0 &&
      (dup2(out_fd, STDOUT_FILENO) < 0 || (merge_stderr && dup2(out_fd, STDERR_FILENO) < 0))) {
    const int e = errno;
    (void)!write(error_fd, &e, sizeof e);
    _exit(127);
  }
  // Our handlers would swallow a signal that arrives before the exec (the child's copy knows no
  // pid to pass it on to): back to the default actions first, then unblock.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &dfl, nullptr);
  sigprocmask(SIG_SETMASK, &mask, nullptr);
  execv(program, argv);
  const int e = errno;
  (void)!write(error_fd, &e, sizeof e);
  _exit(127);
}

}  // namespace

ChildResult run_child(const std::vector<std::string>& args, bool capture, bool merge_stderr) {
  std::vector<std::string> storage = args;
  std::vector<char*> argv;
  argv.reserve(storage.size() + 1);
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string program = resolve_program(storage.at(0));

  ChildResult result;
  std::array<int, 2> pipe_fd = {-1, -1};
  std::array<int, 2> error_fd = {-1, -1};
  if ((capture && pipe2(pipe_fd.data(), O_CLOEXEC) != 0) ||
      pipe2(error_fd.data(), O_CLOEXEC) != 0) {
    result.spawn_error = errno;
    for (const int fd : {pipe_fd[0], pipe_fd[1]}) {
      if (fd >= 0) close(fd);
    }
    return result;
  }
  // Block the forwarded signals until the handler knows the child's pid (no window in which a
  // signal would stop us and orphan the child); the child starts with them unblocked.
  sigset_t forwarded, previous, child_mask;
  sigemptyset(&forwarded);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&forwarded, sig);
  ForwardSignals forward;
  sigprocmask(SIG_BLOCK, &forwarded, &previous);
  child_mask = previous;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigdelset(&child_mask, sig);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Handlers caught here are reset by exec; until then the forwarded signals stay blocked.
    exec_child(program.c_str(),
               argv.data(),
               child_mask,
               parent,
               capture ? pipe_fd[1] : -1,
               capture && merge_stderr,
               error_fd[1]);
  }
  const int fork_errno = errno;
  if (pid > 0) g_child_pid = static_cast<std::sig_atomic_t>(pid);
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  close(error_fd[1]);
  if (capture) close(pipe_fd[1]);
  if (pid < 0) {
    close(error_fd[0]);
    if (capture) close(pipe_fd[0]);
    result.spawn_error = fork_errno;
    return result;
  }
  // EOF when the exec succeeded (the write end closed on exec), else the child's errno.
  int exec_errno = 0;
  ssize_t got = 0;
  do {
    got = read(error_fd[0], &exec_errno, sizeof exec_errno);
  } while (got < 0 && errno == EINTR);
  close(error_fd[0]);
  if (got == static_cast<ssize_t>(sizeof exec_errno)) {
    if (capture) close(pipe_fd[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    g_child_pid = 0;
    result.spawn_error = exec_errno;
    return result;
  }
  if (capture) {
    std::array<char, 4096> buffer{};
    for (;;) {
      const ssize_t n = read(pipe_fd[0], buffer.data(), buffer.size());
      if (n > 0) {
        result.output.append(buffer.data(), static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        break;
      }
    }
    close(pipe_fd[0]);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      result.spawn_error = errno;
      return result;
    }
  }
  g_child_pid = 0;  // reaped: its pid may be reused
  result.forwarded = static_cast<int>(g_forwarded);
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

}  // namespace fingering

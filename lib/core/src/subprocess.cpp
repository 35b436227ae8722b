#include "fingering/core/subprocess.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>

extern char** environ;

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

// Runs argv[0] (searched on PATH when it has no slash) without a shell, so no quoting issues.
// The child is stopped with its parent: see ForwardSignals.
}  // namespace

ChildResult run_child(const std::vector<std::string>& args, bool capture) {
  std::vector<std::string> storage = args;
  std::vector<char*> argv;
  argv.reserve(storage.size() + 1);
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  ChildResult result;
  std::array<int, 2> pipe_fd = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (capture) {
    if (pipe(pipe_fd.data()) != 0) {
      posix_spawn_file_actions_destroy(&actions);
      result.spawn_error = errno;
      return result;
    }
    posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
    posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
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
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setsigmask(&attr, &child_mask);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc == 0) g_child_pid = static_cast<std::sig_atomic_t>(pid);
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  if (capture) close(pipe_fd[1]);
  if (rc != 0) {
    if (capture) close(pipe_fd[0]);
    result.spawn_error = rc;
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

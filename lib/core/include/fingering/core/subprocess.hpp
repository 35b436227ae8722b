#pragma once
// Runs a child program (the report scripts) without a shell, optionally capturing its stdout, and
// stops it with its parent: SIGINT, SIGTERM and SIGHUP received while it runs are passed on to it
// as SIGTERM. The child runs in its own process group, so Ctrl-C in a terminal reaches it once
// (through us), not twice. It also gets SIGTERM when we die without a word (SIGKILL, a crash):
// PR_SET_PDEATHSIG, so no report script outlives `fingering report`.
//
// **Example**:
//   const ChildResult r = run_child({"/usr/bin/python3", "script.py", "--out", dir}, false);
//   if (r.forwarded) return 128 + r.forwarded;  // we were interrupted; the child was stopped
#include <string>
#include <vector>

namespace fingering {

struct ChildResult {
  int spawn_error = 0;  ///< errno of a failed start (e.g. ENOENT: no such interpreter)
  int exit_code = -1;   ///< exit status, -1 when killed by a signal
  int signal = 0;       ///< the signal that killed it, 0 if it exited
  int forwarded = 0;    ///< a SIGINT/SIGTERM/SIGHUP we received and passed on while it ran
  std::string output;   ///< captured stdout (only when asked)
};

/// Runs args[0] (searched on PATH when it has no slash) with args as its argv and waits for it.
/// With capture_stdout, its stdout is returned in `output` (stderr is left alone). Not
/// reentrant: one child at a time per process (the signal handler knows one pid). With
/// merge_stderr (and capture_stdout), the child's stderr goes into `output` too: for probes whose
/// every word is ours to summarise in one line.
ChildResult run_child(const std::vector<std::string>& args,
                      bool capture_stdout,
                      bool merge_stderr = false);

}  // namespace fingering

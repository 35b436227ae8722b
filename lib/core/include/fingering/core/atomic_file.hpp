#pragma once
// Output files appear whole or not at all: write to a temporary file beside the target, then
// rename over it (atomic on POSIX within one file system). An AtomicOutput that is destroyed
// without commit() removes its temporary file, so an error half-way leaves nothing behind; the
// temporary files of live AtomicOutputs are also removed when SIGINT or SIGTERM ends the process
// (see remove_temp_files_on_signal below).
//
// I/O failures are InputErrors of one line naming the target and the OS error, e.g.
// "out/r.h5: cannot write (No space left on device)".
#include <cstddef>
#include <filesystem>
#include <string>

namespace fingering {

/// Throws InputError when `target` exists and `force` is false, or when its folder is missing.
/// `flag` names the target in messages, `force_name` the setting that allows overwriting (the CLI
/// passes its flags: "--out", "--force").
void check_can_write(const std::filesystem::path& target,
                     bool force,
                     const std::string& flag,
                     const std::string& force_name = "force");

class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  /// Where to write now (same folder as the target, hidden, unique name).
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Creates the temporary file now (empty), so that a folder that cannot be written to is
  /// reported before any work: InputError "<target>: cannot create (<OS error>)".
  void create();
  /// Writes `size` bytes as the whole content of the temporary file (created if needed):
  /// InputError "<target>: cannot write (<OS error>)" on a short or failed write.
  void write_all(const void* data, std::size_t size);
  /// Renames the temporary file onto the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  int slot_ = -1;  // in the signal-time registry of live temporary files
  bool committed_ = false;
};

/// A hidden folder beside `target` (".NAME.tmp-XXXXXX") in which a multi-file output is staged
/// before it is moved into place (fingering render). Removed with what it holds when destroyed,
/// and - its files, one level deep - when SIGINT or SIGTERM ends the process, like an
/// AtomicOutput's temporary file. release() hands it over (after it was renamed into place).
class TempFolder {
 public:
  explicit TempFolder(const std::filesystem::path& target);
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  ~TempFolder();
  const std::filesystem::path& path() const { return path_; }
  void release();

 private:
  std::filesystem::path path_;
  int slot_ = -1;
};

/// Writes `text` to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

/// Installs (once per process; AtomicOutput calls it) handlers for SIGINT and SIGTERM that
/// unlink the temporary files of every live AtomicOutput and then end the process with the
/// signal's default action. A signal the process ignores (SIG_IGN) or handles itself stays so.
void remove_temp_files_on_signal();

/// The one line (after "fingering: interrupted: ") that the handlers above print when SIGINT or
/// SIGTERM ends the process: what was stopped, what is kept, how to continue (fingering simulate
/// says its --resume command). Empty: nothing is printed. Not thread-safe against itself: set it
/// from the main thread, before the work it describes.
void set_interrupt_note(const std::string& text);

}  // namespace fingering

// fingering report: figures and a self-contained HTML report from results.h5 files.
//
// Sample runs:
//   fingering report out/images.h5 --out out/report
//   fingering report w200.h5 w400.h5 w600.h5 --out sweep --sweep-key box_width_mm --force
//   fingering report a.h5:0.1 b.h5:0.3 --out mu --sweep-label "friction mu_p"
//
// The work is done by the Python scripts in scripts/report (docs/reports.md), which read only the
// results files. This command checks what it can cheaply (the files exist and are HDF5), finds
// Debian's Python (--python, else env FINGERING_PYTHON, else the one CMake found), probes it for
// numpy/h5py/matplotlib so a missing package is one clear line naming the Debian package, and then
// runs make_report.py with the same arguments. The script validates the format attribute, refuses
// to overwrite without --force, and writes through a temporary folder renamed at the end.

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/subprocess.hpp"

namespace fingering::app {
namespace {

namespace fs = std::filesystem;

struct ReportFlags {
  std::vector<std::string> results;  // FILE or FILE:VALUE
  std::string out;
  std::string sweep_key;
  std::string sweep_label;
  std::string title;
  std::vector<std::string> frames_roots;
  std::string python;
  std::string style;
  std::string vector;
  int dpi = 0;  // 0: the style's default
  bool force = false;
  bool quiet = false;
};

// FILE or FILE:VALUE (a per-file sweep value); a path that exists wins over the split. The
// Python side applies the same rule.
std::string file_part(const std::string& arg) {
  std::error_code ec;
  if (fs::exists(arg, ec) || arg.find(':') == std::string::npos) return arg;
  const std::string head = arg.substr(0, arg.rfind(':'));
  if (!head.empty() && fs::exists(head, ec)) return head;
  return arg;
}

// The HDF5 signature sits at offset 0, or at 512, 1024, 2048, ... after a user block.
bool has_hdf5_signature(const fs::path& path) {
  static constexpr std::array<unsigned char, 8> kSignature = {
      0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return false;
  for (std::uintmax_t offset = 0; offset + kSignature.size() <= size;
       offset = offset == 0 ? 512 : offset * 2) {
    std::array<char, 8> head{};
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(head.data(), static_cast<std::streamsize>(head.size()))) return false;
    if (std::memcmp(head.data(), kSignature.data(), kSignature.size()) == 0) return true;
    if (offset > (std::uintmax_t{1} << 30)) break;
  }
  return false;
}

void check_results_file(const std::string& arg) {
  const std::string path = file_part(arg);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_directory(path, ec)) {
    throw InputError(path + ": is a folder (expected a results.h5 file)");
  }
  // By its type before it is opened: a FIFO blocked the open for ever (issue 23 #9).
  require_regular_file(path, "a results.h5 file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(path + ": cannot read the file");
  if (!has_hdf5_signature(path)) {
    throw InputError(path +
                     ": not an HDF5 file (expected a results.h5 written by `fingering "
                     "images` or `fingering dumps`)");
  }
}

struct PythonChoice {
  std::string exe;
  std::string from;  // which setting named it, for messages
};

PythonChoice choose_python(const ReportFlags& f) {
  if (!f.python.empty()) return {f.python, "--python"};
  if (const char* env = std::getenv("FINGERING_PYTHON"); env != nullptr && *env != '\0') {
    return {env, "env FINGERING_PYTHON"};
  }
  const std::string built_in = FINGERING_PYTHON_DEFAULT;
  if (!built_in.empty()) return {built_in, "the build's FINGERING_PYTHON"};
  return {"python3", "PATH"};
}

// The report scripts: env FINGERING_REPORT_SCRIPTS_DIR, else beside an installed executable
// (<prefix>/bin/fingering -> <prefix>/share/fingering/report, `cmake --install`), else the source
// tree this executable was built from.
fs::path scripts_dir() {
  if (const char* env = std::getenv("FINGERING_REPORT_SCRIPTS_DIR"); env != nullptr && *env) {
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/fingering/report";
    if (fs::exists(installed / "make_report.py", ec)) return installed;
  }
  return FINGERING_REPORT_SCRIPTS_DIR;
}

// What scripts/report/check_deps.py prints when every package imports.
constexpr const char* kProbeAnswer = "fingering-report-deps: ok";

std::string last_line(const std::string& text) {
  const auto end = text.find_last_not_of("\n");
  if (end == std::string::npos) return "";
  const auto begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1,
                     end + 1 - (begin == std::string::npos ? 0 : begin + 1));
}

std::string first_line(const std::string& text) {
  const auto end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

int run_report(const ReportFlags& f) {
  // 1. Cheap checks first: every input is there and is HDF5, and --out is a folder we can create
  // that is none of the inputs.
  std::vector<fs::path> inputs;
  for (const auto& r : f.results) {
    check_results_file(r);
    inputs.emplace_back(file_part(r));
  }
  check_distinct_outputs({{"--out", f.out, true}}, inputs);
  const fs::path dir = scripts_dir();
  const fs::path script = dir / "make_report.py";
  const fs::path probe = dir / "check_deps.py";
  std::error_code ec;
  if (!fs::exists(script, ec) || !fs::exists(probe, ec)) {
    throw InputError("report scripts not found in " + dir.string() +
                     " (set FINGERING_REPORT_SCRIPTS_DIR to the toolkit's scripts/report)");
  }
  // 2. The interpreter and its packages.
  const PythonChoice py = choose_python(f);
  const ChildResult p = run_child({py.exe, probe.string()}, true, true);
  if (p.forwarded != 0) {
    std::fprintf(
        stderr, "fingering: error: interrupted (signal %d); nothing written\n", p.forwarded);
    return 128 + p.forwarded;
  }
  if (p.spawn_error != 0) {
    throw InputError(py.from + ": cannot run Python '" + py.exe + "' (" +
                     std::strerror(p.spawn_error) +
                     "); install the Debian package python3, or name an interpreter with "
                     "--python or env FINGERING_PYTHON");
  }
  // The probe answers with its token on success: an exit 0 from something that is not the probe
  // run by a Python (a shell reading the file, a wrapper) is no answer.
  if (p.exit_code != 0 || p.output.find(kProbeAnswer) == std::string::npos) {
    // Exit 3: the probe's own one line, its last (stderr is merged in: an import warning may
    // come first).
    if (p.exit_code == 3 && !last_line(p.output).empty()) throw InputError(last_line(p.output));
    const std::string line = first_line(p.output);
    throw InputError(
        py.from + ": '" + py.exe + "' failed the import probe (" +
        (p.signal ? "signal " + std::to_string(p.signal) : "exit " + std::to_string(p.exit_code)) +
        (line.empty() ? "" : ": " + line) +
        "); it must be a Python 3 with python3-numpy, python3-h5py, "
        "python3-matplotlib");
  }
  // 3. The report.
  std::vector<std::string> args = {py.exe, script.string()};
  args.insert(args.end(), f.results.begin(), f.results.end());
  args.insert(args.end(), {"--out", f.out});
  if (!f.sweep_key.empty()) args.insert(args.end(), {"--sweep-key", f.sweep_key});
  if (!f.sweep_label.empty()) args.insert(args.end(), {"--sweep-label", f.sweep_label});
  if (!f.title.empty()) args.insert(args.end(), {"--title", f.title});
  for (const auto& root : f.frames_roots) args.insert(args.end(), {"--frames-root", root});
  if (!f.style.empty()) args.insert(args.end(), {"--style", f.style});
  if (f.dpi != 0) args.insert(args.end(), {"--dpi", std::to_string(f.dpi)});
  if (!f.vector.empty()) args.insert(args.end(), {"--vector", f.vector});
  if (f.force) args.emplace_back("--force");
  if (f.quiet) args.emplace_back("--quiet");
  std::fflush(stdout);
  const ChildResult r = run_child(args, false);
  if (r.spawn_error != 0) {
    throw InputError(py.from + ": cannot run Python '" + py.exe + "' (" +
                     std::strerror(r.spawn_error) + ")");
  }
  if (r.signal != 0 && r.forwarded != 0) {
    // Stopped by the signal we passed on before Python could handle it (e.g. at start-up).
    std::fprintf(
        stderr, "fingering: error: interrupted (signal %d); nothing written\n", r.forwarded);
    return 128 + r.forwarded;
  }
  if (r.signal != 0) {
    std::fprintf(
        stderr, "fingering: internal error: the report script was killed by signal %d\n", r.signal);
    return 1;
  }
  // 0 done, 2 bad input (the script printed the line), 1 internal error, 130/143 interrupted or
  // terminated (the script removed its temporary folder and said so).
  if (r.forwarded != 0 && (r.exit_code == 130 || r.exit_code == 143)) return 128 + r.forwarded;
  return r.exit_code;
}

}  // namespace

void register_report(CLI::App& app, Runner& run) {
  CLI::App* cmd = app.add_subcommand(
      "report", "figures (PNG, SVG) and a self-contained HTML report (+ PDF) from results.h5");
  auto f = std::make_shared<ReportFlags>();
  cmd->add_option("results",
                  f->results,
                  "results.h5 files of `fingering images` / `fingering dumps`; FILE:VALUE gives "
                  "a file's swept value")
      ->required();
  cmd->add_option("--out", f->out, "report folder (index.html, report.pdf, figures/)")->required();
  cmd->add_option("--sweep-key",
                  f->sweep_key,
                  "swept parameter: a key of parameters_json, summary_json, the generator's "
                  "truth.json or an HDF5 attribute (e.g. box_width_mm)");
  cmd->add_option("--sweep-label", f->sweep_label, "axis label of the swept parameter");
  cmd->add_option("--title", f->title, "report title");
  cmd->add_option("--frames-root",
                  f->frames_roots,
                  "folder for relative frame paths recorded in the files (repeatable)");
  cmd->add_option("--python",
                  f->python,
                  "Python 3 with numpy, h5py, matplotlib (default: env FINGERING_PYTHON, else "
                  "the build's " FINGERING_PYTHON_DEFAULT ")");
  cmd->add_option("--style",
                  f->style,
                  "figure style: paper (serif, no grid, ticks inside; default) or screen")
      ->check(CLI::IsMember({"paper", "screen"}));
  cmd->add_option("--dpi", f->dpi, "PNG resolution in dots per inch (default: 300, screen: 110)")
      ->check(CLI::Range(20, 2400));
  cmd->add_option("--vector",
                  f->vector,
                  "vector files beside each PNG: comma list of svg, pdf, eps, or none (default: "
                  "svg)");
  cmd->add_flag("--force", f->force, "replace an existing report in --out");
  cmd->add_flag("--quiet", f->quiet, "print only where the report is");
  cmd->callback([f, &run]() { run = [f]() { return run_report(*f); }; });
}

}  // namespace fingering::app

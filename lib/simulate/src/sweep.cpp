#include "fingering/simulate/sweep.hpp"

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/folder_lock.hpp"
#include "fingering/simulate/initial.hpp"
#include "fingering/simulate/setup.hpp"

namespace fingering::simulate {

Sweep parse_sweep(const std::string& text, const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(what + " " + text + ": expected key=v1,v2,... (e.g. contact.friction=0,0.1)");
  Sweep sw{text.substr(0, eq), {}};
  if (sw.key.find_first_of("/\\ \t") != std::string::npos)
    throw InputError(what + " " + text + ": the key '" + sw.key + "' is not a config key");
  std::stringstream values(text.substr(eq + 1));
  for (std::string v; std::getline(values, v, ',');) {
    if (v.empty() || v.find_first_of("/\\ \t") != std::string::npos)
      throw InputError(what + " " + text + ": value " + std::to_string(sw.values.size() + 1) +
                       " '" + v + "' is empty or not a folder name");
    for (const auto& u : sw.values)
      if (u == v) throw InputError(what + " " + text + ": value '" + v + "' is given twice");
    sw.values.push_back(v);
  }
  if (sw.values.size() < 2)
    throw InputError(what + " " + text + ": a sweep needs two values at least");
  return sw;
}

void prepare_sweep(const Config& base,
                   const Sweep& sw,
                   const std::filesystem::path& dir,
                   const RunOptions& options,
                   const std::string& what) {
  std::vector<std::string> configs;
  for (const auto& v : sw.values) {
    Config c = base;
    apply_set(c, sw.key + "=" + v, what);
    // Everything the run will check before its folder is made, for every value now: a bad
    // value must not leave a half-made sweep (issue 23 #4).
    const double dt = checked_poured_dt(c, options.unstable_dt, options.names.unstable_dt);
    check_step_counts(c, dt);
    configs.push_back(to_toml(c));
  }
  const std::string out = options.names.out + " " + dir.string();
  if (std::filesystem::exists(dir) && !options.force)
    throw InputError(out + ": exists (pass " + options.names.force + " to overwrite)");
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir))
    throw InputError(out + ": exists and is not a folder");
  std::error_code made;
  std::filesystem::create_directories(dir, made);
  if (made) throw InputError(out + ": cannot create the folder (" + made.message() + ")");
  // One writer per folder, as for a run: a sweep --force into a folder that a run (or another
  // sweep) is writing took it with exit 0 (issue 23 #7). run_sweep locks it again for the runs.
  const FolderLock lock(dir, out);
  for (std::size_t i = 0; i < sw.values.size(); ++i) {
    const auto run_dir = sw.folder(dir, sw.values[i]);
    std::error_code ec;
    // force: this sweep's runs start afresh (a complete run of an earlier sweep is not kept).
    if (options.force) std::filesystem::remove_all(run_dir, ec);
    std::filesystem::create_directories(run_dir, ec);
    if (ec)
      throw InputError(options.names.out + " " + run_dir.string() + ": cannot create (" +
                       ec.message() + ")");
    write_text_atomically(run_dir / "config.toml", configs[i]);
  }
  std::string list = "key = " + sw.key + "\nvalues =";
  for (const auto& v : sw.values) list += " " + v;
  write_text_atomically(dir / "sweep.txt", list + "\n");
}

SweepSummary run_sweep(const std::filesystem::path& dir, RunOptions opt, const std::string& what) {
  std::ifstream in(dir / "sweep.txt");
  Sweep sw;
  std::string line, word;
  if (std::getline(in, line) && line.rfind("key = ", 0) == 0) sw.key = line.substr(6);
  if (std::getline(in, line) && line.rfind("values =", 0) == 0) {
    std::istringstream values(line.substr(8));
    while (values >> word) sw.values.push_back(word);
  }
  if (sw.key.empty() || sw.values.empty())
    throw InputError(opt.names.resume + " " + (dir / "sweep.txt").string() + ": not a sweep list");
  const FolderLock lock(dir, what + " " + dir.string());  // see prepare_sweep
  SweepSummary summary{sw.key, sw.values.size(), 0};
  for (const auto& v : sw.values) {
    opt.out_dir = sw.folder(dir, v);
    opt.names.out = what + " " + sw.key + "=" + v;
    if (run_is_complete(opt.out_dir)) {
      // A stop after its marker left .parts (found by scripts/reliability_generator.py).
      const FolderLock run_lock(opt.out_dir, opt.names.out);
      tidy_complete_run(opt.out_dir);
      ++summary.already_complete;
      continue;
    }
    if (!opt.quiet)
      std::fprintf(stderr,
                   "simulate: sweep %s = %s -> %s\n",
                   sw.key.c_str(),
                   v.c_str(),
                   opt.out_dir.c_str());
    if (std::filesystem::exists(opt.out_dir / "checkpoint.bin")) {
      run_resume(opt.out_dir, std::nullopt, opt);
    } else {
      Config c = preset_config("small");
      load_toml_file(c, opt.out_dir / "config.toml");
      RunOptions fresh = opt;
      // Our own folder, started but killed before its first checkpoint: overwrite it (and
      // only that: the dt check stays as the sweep was made).
      fresh.force = true;
      run_fresh(c, fresh);
    }
  }
  return summary;
}

}  // namespace fingering::simulate

// fingering ensemble: replicate runs of one system (other seeds, other experiments) combined
// (lib/ensemble, docs/user-guide.md "Replicates"): mean n(k_c) with the spread's standard error,
// the k_c distribution, lambda_c with its error, and chi^2 of the spread against the fit errors.
//
//   fingering ensemble seed1.h5 seed2.h5 seed3.h5 --out ens.json
//
// Steps: 1. every file read and checked (nothing is written before all are); 2. combined;
// 3. ens.json written to a temporary file and renamed; 4. a short account on stdout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/ensemble/ensemble_io.hpp"

namespace fingering::app {
namespace {

struct EnsembleFlags {
  std::vector<std::filesystem::path> results;
  std::filesystem::path out;
  double alpha = 0.05;
  bool force = false;
  bool quiet = false;
  std::vector<std::string> argv;
};

int run_ensemble(const EnsembleFlags& f) {
  if (f.results.size() < 2) {
    throw InputError("ensemble: expected at least 2 results files (replicates), got " +
                     std::to_string(f.results.size()));
  }
  require_in_range(f.alpha, Range{0.0, 1.0, true, true}, "--alpha", "a significance level");
  check_distinct_outputs({{"--out", f.out}}, f.results);
  check_can_write(f.out, f.force, "--out", "--force");
  std::vector<ensemble::Replicate> reps;
  for (const auto& p : f.results) reps.push_back(ensemble::read_replicate(p));
  const ensemble::Ensemble e = ensemble::combine(reps, f.alpha);
  write_text_atomically(f.out, ensemble::ensemble_json(e, reps, f.argv));
  if (f.quiet) return 0;
  std::printf("replicates             %zu (a mode grew in %zu)\n", e.replicates, e.n.count);
  if (e.n.count >= 2) {
    std::printf(
        "n(k_c)                 %.4g +- %.2g 1/s (mean +- s.e. of the spread, sd %.2g; 95 %%: "
        "+- %.2g = t_%zu %.3g s.e.)\n",
        e.n.mean,
        e.n.se,
        e.n.sd,
        e.n.half_width_95,
        e.n.count - 1,
        e.n.t95);
    if (std::isfinite(e.chi2)) {
      std::printf("fit errors alone       %.4g +- %.2g 1/s; chi2 %.3g / %zu dof, p %.3g%s\n",
                  e.n_weighted_mean_per_s,
                  e.n_weighted_stderr_per_s,
                  e.chi2,
                  e.dof,
                  e.p_value,
                  e.spread_exceeds_fit_errors ? " (spread exceeds the fit errors)" : "");
    }
    std::printf("lambda_c               %.4g +- %.2g mm\n",
                e.lambda_c.mean * 1e3,
                e.lambda_c_error_m * 1e3);
  }
  std::printf("k_c distribution      ");
  for (const auto& c : e.k_c_distribution) std::printf(" %.4g/mm x%zu", c.k_per_m * 1e-3, c.count);
  std::printf(
      "\nnote                   %s\nwrote                  %s\n", e.note.c_str(), f.out.c_str());
  return 0;
}

}  // namespace

void register_ensemble(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<EnsembleFlags>();
  CLI::App* cmd = app.add_subcommand(
      "ensemble", "replicate results.h5 of one system -> mean n(k_c) +- spread, k_c, chi^2");
  cmd->add_option("results", f->results, "results.h5 of images or dumps, one per replicate")
      ->required();
  cmd->add_option("--out", f->out, "ensemble JSON to write")->required();
  cmd->add_option("--alpha", f->alpha, "level below which the spread exceeds the fit errors")
      ->capture_default_str();
  cmd->add_flag("--force", f->force, "overwrite an existing --out");
  cmd->add_flag("--quiet", f->quiet, "no account on stdout");
  cmd->callback([f, &run, argv] {
    f->argv = argv;
    run = [f] { return run_ensemble(*f); };
  });
}

}  // namespace fingering::app

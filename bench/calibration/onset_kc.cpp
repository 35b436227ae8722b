// Calibration of the onset and of k_c over synthetic interfaces (docs/calibration.md, "The onset
// and k_c"): the cases of lib/growth/tests/onset_cases.hpp through the whole analysis
// (analyse_interfaces), once with the onset on the coherent plateau (the default) and once on the
// plateau as measured. Prints one table row per basis and noise model: coverage and bias of
// onset +- 2 s.e. for every grown mode of the truth whose coherent plateau is resolved (the
// others' onsets are upper bounds: how often truth <= bound + 2 s.e.), how often k_c is the truth's
// peak, a neighbour, a harmonic or an artefact, the false grown modes, and that the rates are the
// same either way. Run once by hand (not a ctest):
//   build/ci/bench/fingering_bench_onset_kc [interfaces per row, default 40] [first seed]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "fingering/growth/interface_analysis.hpp"
#include "onset_cases.hpp"

namespace {

using namespace fingering::growth;
namespace oc = onset_cases;

struct OnsetTally {
  std::size_t fits = 0, covered = 0, unresolved = 0, bound_holds = 0;
  double sum_e = 0, sum_e2 = 0, sum_z2 = 0;
  void add(double e, double se, bool resolved) {
    if (!resolved) {
      // An upper bound: it holds when the truth is below it + 2 s.e.
      ++unresolved;
      if (e >= -2 * se) ++bound_holds;
      return;
    }
    ++fits;
    if (std::abs(e) <= 2 * se) ++covered;
    sum_e += e;
    sum_e2 += e * e;
    sum_z2 += (e / se) * (e / se);
  }
  double bias() const {
    return fits ? sum_e / static_cast<double>(fits) : std::numeric_limits<double>::quiet_NaN();
  }
  double bias_se() const {
    const double f = static_cast<double>(fits), b = bias();
    return std::sqrt(std::max(0.0, sum_e2 / f - b * b) / f);
  }
};

struct Row {
  OnsetTally coherent, measured, coherent_kc;
  std::size_t verdict[5] = {0, 0, 0, 0, 0};
  std::size_t false_growth = 0, harmonic_grew = 0, harmonic_labelled = 0, missed = 0;
  double max_rate_change = 0;
};

void tally(const oc::Case& c, const InterfaceAnalysis& a, OnsetTally& t, OnsetTally* kc) {
  for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
    const ModeFit& f = a.growth.modes[i];
    const oc::TrueMode* truth = oc::truth_of(c, f.k_per_m);
    if (!truth || !a.growth.independent(i) || !(f.onset_stderr_s > 0)) continue;
    t.add(f.onset_s - truth->onset_s, f.onset_stderr_s, f.onset_note.empty());
    if (kc && a.growth.kc_index == i) {
      kc->add(f.onset_s - truth->onset_s, f.onset_stderr_s, f.onset_note.empty());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t interfaces = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 40;
  const unsigned long first_seed = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 0;
  struct Spec {
    bool wall;
    double tau;
    const char* name;
  };
  const Spec specs[] = {{true, 0.0, "white"},
                        {true, 0.4, "AR(1) tau 0.4 s"},
                        {true, 1.0, "AR(1) tau 1 s"},
                        {false, 0.0, "white"},
                        {false, 0.4, "AR(1) tau 0.4 s"},
                        {false, 1.0, "AR(1) tau 1 s"}};
  std::printf(
      "| basis | noise | interfaces | onset fits | coherent: coverage of +-2 s.e. | bias (+- s.e.) "
      "| rms z | unresolved (bound holds) | k_c onset: coverage, bias | measured plateau: coverage "
      "| bias (+- "
      "s.e.) | k_c peak / neighbour / harmonic / artefact / none | false grown | harmonic grew "
      "(labelled) | max rate change |\n");
  for (std::size_t r = 0; r < 6; ++r) {
    const Spec& sp = specs[r];
    Row row;
    AnalysisOptions coherent;
    coherent.spectrum.max_mode = sp.wall ? 40 : 20;  // k up to 0.1 1/mm either way
    AnalysisOptions measured = coherent;
    measured.kc.onset_coherent_plateau = false;
    for (std::size_t s = 0; s < interfaces; ++s) {
      const std::uint64_t seed = 3000000 + 7919 * (first_seed + s) + 100003 * r;
      const oc::Case c = oc::make_case(sp.wall, sp.tau, seed);
      const InterfaceAnalysis a = analyse_interfaces(c.history, coherent);
      const InterfaceAnalysis b = analyse_interfaces(c.history, measured);
      tally(c, a, row.coherent, &row.coherent_kc);
      tally(c, b, row.measured, nullptr);
      const ModeFit* kc = a.growth.kc();
      ++row.verdict[static_cast<int>(oc::kc_verdict(c, kc != nullptr, kc ? kc->k_per_m : 0))];
      for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
        const ModeFit& f = a.growth.modes[i];
        row.max_rate_change =
            std::max(row.max_rate_change, std::abs(f.n_per_s - b.growth.modes[i].n_per_s));
        const int m = oc::mode_number(c, f.k_per_m);
        const bool truth = oc::truth_of(c, f.k_per_m) != nullptr;
        if (truth && f.status != ModeStatus::kGrew) ++row.missed;
        if (m == 2 * c.m_c && f.status == ModeStatus::kGrew) {
          ++row.harmonic_grew;
          if (a.growth.roles[i].exclusion == KcExclusion::kHarmonic) ++row.harmonic_labelled;
          continue;
        }
        if (!truth && a.growth.independent(i)) ++row.false_growth;
      }
    }
    const auto pct = [](std::size_t a, std::size_t b) {
      return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b)
               : std::numeric_limits<double>::quiet_NaN();
    };
    const OnsetTally& co = row.coherent;
    const OnsetTally& me = row.measured;
    const OnsetTally& ck = row.coherent_kc;
    std::printf(
        "| %s | %s | %zu | %zu | %.1f %% | %+.3f s (+- %.3f) | %.2f | %zu (%zu) | %.1f %%, %+.3f s "
        "| "
        "%.1f %% | %+.3f s (+- %.3f) | %zu / %zu / %zu / %zu / %zu | %zu | %zu (%zu) | %.1e |\n",
        sp.wall ? "wall" : "box",
        sp.name,
        interfaces,
        co.fits,
        pct(co.covered, co.fits),
        co.bias(),
        co.bias_se(),
        std::sqrt(co.sum_z2 / static_cast<double>(co.fits)),
        co.unresolved,
        co.bound_holds,
        pct(ck.covered, ck.fits),
        ck.bias(),
        pct(me.covered, me.fits),
        me.bias(),
        me.bias_se(),
        row.verdict[0],
        row.verdict[1],
        row.verdict[2],
        row.verdict[3],
        row.verdict[4],
        row.false_growth,
        row.harmonic_grew,
        row.harmonic_labelled,
        row.max_rate_change);
    std::fflush(stdout);
  }
  return 0;
}

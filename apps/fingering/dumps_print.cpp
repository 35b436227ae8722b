#include "dumps_print.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fingering/core/units.hpp"

namespace fingering::app {

// Suspicious input that is not an error: said on stderr, not only in the summary.
void warn_dumps(const dumps::Analysis& a, const std::vector<std::filesystem::path>& contact_files) {
  if (a.heavy_below_light_at_start) {
    std::fprintf(stderr,
                 "fingering: warning: %s: at t = %g s the heavy phase lies below the light one "
                 "(mean z %.4g mm < %.4g mm); are --heavy-type and --light-type swapped?\n",
                 a.snapshots.front().source.c_str(),
                 a.snapshots.front().time_s,
                 units::m_to_mm(a.heavy_mean_z_at_start_m),
                 units::m_to_mm(a.light_mean_z_at_start_m));
  }
  if (!a.unmatched_contact_steps.empty()) {
    const auto& files = contact_files;
    std::fprintf(stderr,
                 "fingering: warning: %s: contacts for %zu step(s) with no snapshot (first: step "
                 "%lld); not used\n",
                 files.empty() ? "contacts" : files.front().c_str(),
                 a.unmatched_contact_steps.size(),
                 static_cast<long long>(a.unmatched_contact_steps.front()));
  }
}

void print_dumps(const dumps::Analysis& a, const dumps::Options& o, const OutputFlags& out) {
  print_analysis(a.growth, out);
  if (out.quiet) return;
  std::printf("snapshots              %zu\n", a.snapshots.size());
  std::printf("bulk solid fraction    %.3f\n", a.solid_fraction_mean);
  std::vector<double> yy;
  for (double y : a.yield.yield_parameter) {
    if (std::isfinite(y)) yy.push_back(y);
  }
  if (!yy.empty()) {
    std::printf(
        "Y(t)                   %.3g ... %.3g at %zu snapshots (lambda_c %.4g mm from %s)\n",
        *std::min_element(yy.begin(), yy.end()),
        *std::max_element(yy.begin(), yy.end()),
        yy.size(),
        units::m_to_mm(a.lambda_c_m),
        a.lambda_c_source == "given" ? "--lambda-c-mm" : a.lambda_c_source.c_str());
  }
  if (a.yield.yield_at_onset) {
    std::printf("Y at onset             %.3g vs Y_c %.3g +- %.3g: %s\n",
                *a.yield.yield_at_onset,
                o.yield.Y_c,
                o.yield.Y_c_error,
                a.yield.note.c_str());
  } else if (!a.yield.available) {
    std::printf("yield parameter        %s\n", a.yield.note.c_str());
  }
  print_written(out);
}

}  // namespace fingering::app

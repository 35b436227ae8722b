#include "basis_warning.hpp"

#include <cstdio>

#include "fingering/spectral/basis_check.hpp"

namespace fingering::app {

void warn_if_other_basis(const InterfaceHistory& history,
                         spectral::Basis used,
                         std::optional<double> until_s) {
  if (used == spectral::Basis::kWindowFft) return;  // chosen for comparison, not for k_c
  const spectral::BasisCheck c = spectral::check_basis(history, used, until_s);
  if (!c.mismatch) return;
  std::fprintf(stderr,
               "fingering: warning: %s; analyse with --basis %s\n",
               c.message.c_str(),
               spectral::to_string(c.fits));
}

}  // namespace fingering::app

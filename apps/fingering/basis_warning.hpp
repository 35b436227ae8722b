#pragma once
// The one warning line both front ends (images, dumps) print when the interface lives in the
// other spectrum basis (lib/spectral/basis_check.hpp): the test is the library's, the flag that
// fixes it is the front end's.
#include <optional>

#include "fingering/core/interface_history.hpp"
#include "fingering/spectral/spectrum.hpp"

namespace fingering::app {

/// Prints "fingering: warning: <why>; analyse with --basis <other>" on stderr when the
/// interface's spectrum shows the pattern of the basis not used (nothing for --basis fft).
/// `until_s`: frames from then on are not tested (the interface nears the region's edge).
void warn_if_other_basis(const InterfaceHistory& history,
                         spectral::Basis used,
                         std::optional<double> until_s);

}  // namespace fingering::app

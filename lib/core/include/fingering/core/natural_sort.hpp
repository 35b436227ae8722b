#pragma once
// Natural name order: digit runs compare as numbers, so frame_2 sorts before frame_10.
#include <string_view>

namespace fingering {

/// True when a sorts before b in natural order (ties broken by plain byte order).
bool natural_less(std::string_view a, std::string_view b);

}  // namespace fingering

#pragma once
// Everything in fingering::theory (see docs/theory.md).
#include "fingering/theory/bed.hpp"
#include "fingering/theory/dispersion.hpp"
#include "fingering/theory/fastest_mode.hpp"
#include "fingering/theory/rheology.hpp"
#include "fingering/theory/viscosity.hpp"

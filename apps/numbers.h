#pragma once
// One rule for every number a user gives, on the command line or in a scene file: it is a
// finite number inside the option's range. CLI11's own CLI::Range lets NaN through (every
// comparison with NaN is false), and a NaN camera angle reaches Embree as a NaN ray.
#include <string>

#include <CLI/CLI.hpp>

#include "shading/image.h"  // kMaxImageSide

namespace lw {

// Positions and lengths (eye, target, translate, ortho height) beyond this are refused: the
// mesh is stored in float, so a camera 1e12 units away sees it as one point, and Embree's
// ray set-up overflows near 1e30.
inline constexpr double kMaxCoordinate = 1e9;

// Empty when lo <= value <= hi; else why not: "expected a finite number from LO to HI".
std::string number_problem(double value, double lo, double hi);

// Throws InputError "`what` VALUE: expected a finite number from LO to HI" unless
// lo <= value <= hi (so never for NaN or an infinity).
void check_number(const std::string& what, double value, double lo, double hi);

// The same rule as a CLI11 check: `->check(finite_range(0.1, 179.0))`.
CLI::Validator finite_range(double lo, double hi);

}  // namespace lw

#include "apps/numbers.h"

#include <charconv>
#include <cmath>

#include "geometry/error.h"

namespace lw {

namespace {

std::string shortest(double v) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return ec == std::errc() ? std::string(text, end) : std::to_string(v);
}

}  // namespace

std::string number_problem(double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return {};
  return "expected a finite number from " + shortest(lo) + " to " + shortest(hi);
}

void check_number(const std::string& what, double value, double lo, double hi) {
  const std::string problem = number_problem(value, lo, hi);
  if (!problem.empty()) throw InputError(what + " " + shortest(value) + ": " + problem);
}

CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double value = 0;
        // CLI11 converts the text to the option's type after the checks; read it as a double
        // here, as CLI::Range does, so "nan", "inf" and "1e999" are all seen.
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "': not a number";
        const std::string problem = number_problem(value, lo, hi);
        return problem.empty() ? problem : "'" + text + "': " + problem;
      },
      "NUMBER in [" + shortest(lo) + " - " + shortest(hi) + "]", "FINITE_RANGE");
}

}  // namespace lw

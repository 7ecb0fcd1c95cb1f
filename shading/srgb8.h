#pragma once
// Linear light to an 8-bit sRGB level, exactly (the level nearest 255 x the sRGB curve of the
// value, computed in double), without a powf: a print-size image has hundreds of millions of
// channels to encode, for the PNG and again for the PDF, and powf was a tenth of such a run.
#include <cstdint>

namespace lw {

// Values <= 0 (and NaN) give 0, values >= 1 give 255.
std::uint8_t srgb8_from_linear(float linear);

}  // namespace lw

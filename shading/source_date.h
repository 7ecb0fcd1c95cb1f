#pragma once
// The one date an output may carry. Without SOURCE_DATE_EPOCH (reproducible-builds.org's
// convention) PDF, TIFF and EXR carry none, so two runs give the same bytes; with it, they
// carry that moment (seconds since 1970, UTC) where the format has a date field.
#include <string>

namespace lw {

// SOURCE_DATE_EPOCH formatted with strftime's `format` in UTC; empty when it is unset or not
// a whole number of seconds.
std::string source_date(const char* format);

}  // namespace lw

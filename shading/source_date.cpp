#include "shading/source_date.h"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace lw {

std::string source_date(const char* format) {
  const char* text = std::getenv("SOURCE_DATE_EPOCH");
  if (text == nullptr || *text == '\0') return {};
  long long seconds = 0;
  const char* end = text + std::strlen(text);
  const auto [ptr, ec] = std::from_chars(text, end, seconds);
  if (ec != std::errc() || ptr != end || seconds < 0) return {};
  const std::time_t t = std::time_t(seconds);
  std::tm utc{};
  if (::gmtime_r(&t, &utc) == nullptr) return {};
  char out[64];
  const std::size_t n = std::strftime(out, sizeof out, format, &utc);
  return std::string(out, n);
}

}  // namespace lw

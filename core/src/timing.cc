#include "lipcart/timing.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace lipcart {

bool ParseFrameRate(const char* text, FrameRate* out) {
  std::string s(text);
  const auto slash = s.find('/');
  if (slash != std::string::npos) {
    char* end = nullptr;
    const long long num = std::strtoll(s.c_str(), &end, 10);
    if (end != s.c_str() + slash) return false;
    const char* den_start = s.c_str() + slash + 1;
    const long long den = std::strtoll(den_start, &end, 10);
    if (end == den_start || *end != '\0') return false;
    FrameRate r{num, den};
    if (!r.valid()) return false;
    *out = r;
    return true;
  }
  char* end = nullptr;
  const double hz = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(hz) || hz <= 0 || hz > 1e6) return false;
  // NTSC-family rates such as 59.94 and 29.97 are k*1000/1001 for an integer k.
  const double k = std::round(hz * 1001.0 / 1000.0);
  // Decimal forms like 59.94 and 29.97 are rounded (by 1e-6 relative); accept 2e-6.
  if (std::abs(k * 1000.0 / 1001.0 - hz) < 2e-6 * hz && std::abs(hz - std::round(hz)) > 1e-9) {
    const FrameRate r{static_cast<int64_t>(k) * 1000, 1001};
    if (!r.valid()) return false;
    *out = r;
    return true;
  }
  const double milli = std::round(hz * 1000.0);
  if (std::abs(milli / 1000.0 - hz) > 1e-9) return false;
  FrameRate r{static_cast<int64_t>(milli), 1000};
  if (r.num <= 0) return false;
  // Reduce 60000/1000 to 60/1.
  int64_t a = r.num, b = r.den;
  while (b != 0) {
    const int64_t t = a % b;
    a = b;
    b = t;
  }
  r.num /= a;
  r.den /= a;
  if (!r.valid()) return false;
  *out = r;
  return true;
}

}  // namespace lipcart

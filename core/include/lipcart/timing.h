// Exact time arithmetic. Phone times are integers in HTK units (100 ns ticks); frame rates
// are rationals. Frame n of a track at rate num/den Hz is at exactly n*den/num seconds,
// computed from integers every time, never by accumulating float increments.
#pragma once

#include <cstdint>

namespace lipcart {

// 100 ns, the unit of HTK label files.
using Ticks = int64_t;
inline constexpr Ticks kTicksPerSecond = 10'000'000;

inline constexpr double TicksToSeconds(Ticks t) {
  return static_cast<double>(t) / static_cast<double>(kTicksPerSecond);
}

// A frame rate of num/den frames per second. The default is NTSC's 60000/1001 = 59.94 Hz.
struct FrameRate {
  int64_t num = 60000;  // frames ...
  int64_t den = 1001;   // ... per this many seconds

  double hz() const { return static_cast<double>(num) / static_cast<double>(den); }

  // Time of frame n in seconds: n * den / num, exact up to one rounding.
  double FrameSeconds(int64_t n) const {
    return static_cast<double>(n * den) / static_cast<double>(num);
  }

  // Index of the last frame at or before time t: floor(t * num / (den * 1e7)).
  // Valid for t >= 0 and t * num below 9.2e18 (for num = 1e6, t up to 9.2e12 ticks).
  int64_t LastFrameAtOrBefore(Ticks t) const { return (t * num) / (den * kTicksPerSecond); }

  // Number of frames covering [0, end] inclusive of frame 0: floor(end * rate) + 1.
  int64_t FramesCovering(Ticks end) const { return LastFrameAtOrBefore(end) + 1; }

  bool valid() const { return num > 0 && den > 0 && num <= 1'000'000 && den <= 1'000'000; }

  friend bool operator==(const FrameRate&, const FrameRate&) = default;
};

// Parses "59.94", "60000/1001" or "100" into a FrameRate. A non-integer decimal within
// 2e-6 (relative) of k*1000/1001 is taken as that NTSC-family rate (59.94 -> 60000/1001);
// other decimals must have at most 3 decimals (value*1000/1000, reduced). Returns false on
// malformed input and on rates that are not valid().
bool ParseFrameRate(const char* text, FrameRate* out);

}  // namespace lipcart

// kinema — the check every settings guard shares: can this value be a rate,
// a period, a pressure, a length or a weight? Such a value is above zero and
// finite; NaN fails the comparison, so it is refused too. pipeline_fuzz found
// each guard that calls this by feeding 0, a negative value, infinity or NaN
// (review9: an infinite rate made every interval a gap, a zero reference
// pressure every altitude NaN).
#pragma once
#include <cmath>

namespace kinema {

inline bool positive_finite(float x) { return x > 0.0f && std::isfinite(x); }

}  // namespace kinema

#include "apps/kinema/decision_tuning.hpp"

#include <cmath>
#include <cstdio>

namespace kinema::cli {
namespace {

using Steps = std::vector<int>;

// Class weights: log steps of 0.1 (10 %, finer than the row-by-row F1
// resolves) up to e^1.5 = 4.5 either way, which already turns a 0.18 vote
// share into an even 0.5 against 0.82.
constexpr float kWeightLogStep = 0.1f;
constexpr int kWeightMaxStep = 15;
// Holds: up to 10 classified windows (2 s at spsw's 0.2 s: longer than most
// of its segments).
constexpr int kMaxSearchedHoldWindows = 10;
// Coordinate-ascent passes over the classes (each pass tries every step of
// every class; the search stops early once a pass changes nothing).
constexpr int kTuningPasses = 3;

Tuning weights_of(const Steps& st) {
  Tuning t;
  for (int v : st) t.class_weights.push_back(std::exp(static_cast<float>(v) * kWeightLogStep));
  return t;
}

Tuning holds_of(const Steps& st) {
  Tuning t;
  for (int v : st) t.min_windows.push_back(static_cast<uint8_t>(v));
  return t;
}

std::string weights_text(const Tuning& t) {
  std::string out;
  char buf[32];
  for (float v : t.class_weights) {
    std::snprintf(buf, sizeof buf, " %.3f", static_cast<double>(v));
    out += buf;
  }
  return out;
}

std::string holds_text(const Tuning& t) {
  std::string out;
  for (uint8_t h : t.min_windows) out += " " + std::to_string(h);
  return out;
}

}  // namespace

const TuningSearch kWeightSearch{"class weights", -kWeightMaxStep, kWeightMaxStep, weights_of, weights_text};
const TuningSearch kHoldSearch{"min windows", 0, kMaxSearchedHoldWindows, holds_of, holds_text};

Tuning choose_tuning(const TuningSearch& search, size_t class_count,
                     const std::function<double(const Tuning&)>& score) {
  Steps steps(class_count, 0);
  double best = score(search.of(steps));
  for (int pass = 0; pass < kTuningPasses; ++pass) {
    bool improved = false;
    for (size_t c = 0; c < class_count; ++c) {
      for (int v = search.lo; v <= search.hi; ++v) {
        if (v == steps[c]) continue;
        Steps trial = steps;
        trial[c] = v;
        const double f = score(search.of(trial));
        if (f > best) {
          best = f;
          steps = trial;
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  return search.of(steps);
}

}  // namespace kinema::cli

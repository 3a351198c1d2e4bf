// Writes pipeline_fuzz's seed corpus: short simulated streams (drivers/sim)
// encoded in pipeline_fuzz_format.hpp, one file each, so that the fuzzer
// starts from walks, stairs, lifts, shakes and rest that reach the
// detectors' deeper states (a confirmed walk, a climb, a gesture, an
// activity) instead of from noise.
// Usage: pipeline_fuzz_seeds DIR
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/sim/motion_simulator.hpp"
#include "tests/fuzz/pipeline_fuzz_format.hpp"

namespace {

using namespace kinema;
using namespace kinema::fuzz;

struct Seed {
  const char* scenario;
  int rate_index;      ///< kRatesHz: the stream's rate (and the simulator's)
  Op imu_op;           ///< kOpImu6, kOpImu9 or kOpAccel
  double baro_rate_hz; ///< 0: none
  double duration_s;
  ModelChoice model;
  Delivery delivery;
  bool c_api;
  bool nominal_rate;   ///< tell the engine the rate (else it measures it)
  int start_index;     ///< kStartTimesUs
  Misfit misfit;       ///< how the model is made not to fit
  uint8_t cli_options; ///< header[4]: the CLI's detector options (0: defaults)
  uint8_t integrator;  ///< header[5]: the integrator's settings (0: defaults)
};

/// header[4] from the tables' indices (pipeline_fuzz_format.hpp).
constexpr uint8_t cli(int height, int sensitivity, int floor, int activity_every) {
  return static_cast<uint8_t>(height | sensitivity << 2 | floor << 4 | activity_every << 6);
}
/// header[5] from its fields.
constexpr uint8_t integrator(int reference, StepGate gate, Decision decision, bool attitude_every_sample,
                             bool stream_ends) {
  return static_cast<uint8_t>(reference | gate << 2 | decision << 4 |
                              (attitude_every_sample ? kAttitudeEverySampleBit : 0) |
                              (stream_ends ? kStreamEndsBit : 0));
}

// The first ten run at the defaults; the rest put the settings at the ends
// of their ranges on the streams that reach them (a walk for the height and
// the gates, stairs and a lift for the floors, a shake for the sensitivity).
constexpr Seed kSeeds[] = {
    {"walk_pocket", 4, kOpImu9, 25.0, 12.0, kModelHaptWaist, kDeliveryPollEach, false, true, 1, kMisfitNone, 0, 0},
    {"stairs_up", 4, kOpImu6, 10.0, 20.0, kModelSpswPhone, kDeliveryCallback, true, false, 0, kMisfitNone, 0, 0},
    {"shake", 5, kOpImu6, 0.0, 6.0, kModelSpswWatch, kDeliveryPollSmall, false, false, 3, kMisfitNone, 0, 0},
    {"lift", 3, kOpImu6, 5.0, 20.0, kModelSpswPhone, kDeliveryPollEach, true, true, 5, kMisfitNone, 0, 0},
    {"still", 2, kOpAccel, 1.0, 10.0, kModelNone, kDeliveryPollEach, false, false, 2, kMisfitNone, 0, 0},
    {"rotate_x", 6, kOpImu9, 0.0, 3.0, kModelHaptWaist, kDeliveryCallback, false, true, 0, kMisfitNone, 0, 0},
    {"walk_pocket", 2, kOpAccel, 1.0, 12.0, kModelNone, kDeliveryPollEach, true, false, 6, kMisfitNone, 0, 0},
    {"stairs_down", 4, kOpImu6, 25.0, 12.0, kModelHaptWaist, kDeliveryPollRare, false, true, 7, kMisfitNone, 0, 0},
    {"walk_pocket", 3, kOpImu6, 0.0, 6.0, kModelSpswPhone, kDeliveryPollEach, false, true, 0, kMisfitRateHuge, 0, 0},
    {"walk_pocket", 3, kOpImu6, 0.0, 6.0, kModelHaptWaist, kDeliveryCallback, true, false, 1, kMisfitWindowHuge, 0, 0},
    {"walk_pocket", 4, kOpImu6, 10.0, 12.0, kModelSpswPhone, kDeliveryPollEach, false, true, 1, kMisfitNone,
     cli(1, 2, 1, 1), integrator(1, kStepGateShortest, kDecisionQuickest, true, false)},
    {"walk_pocket", 5, kOpImu9, 0.0, 8.0, kModelHaptWaist, kDeliveryCallback, false, false, 0, kMisfitNone,
     cli(2, 1, 2, 2), integrator(2, kStepGateLongest, kDecisionSlowest, false, true)},
    {"stairs_up", 4, kOpImu6, 25.0, 20.0, kModelSpswPhone, kDeliveryPollSmall, false, true, 5, kMisfitNone,
     cli(1, 0, 1, 3), integrator(3, kStepGateWide, kDecisionSmoothed, true, true)},
    {"lift", 3, kOpImu6, 5.0, 20.0, kModelSpswWatch, kDeliveryPollEach, false, true, 0, kMisfitNone,
     cli(0, 0, 1, 1), integrator(2, kStepGateDefault, kDecisionQuickest, false, true)},
    {"shake", 6, kOpImu6, 0.0, 6.0, kModelNone, kDeliveryPollEach, false, true, 1, kMisfitNone,
     cli(0, 2, 0, 0), integrator(0, kStepGateShortest, kDecisionDefault, true, false)},
    {"stairs_down", 4, kOpImu6, 10.0, 12.0, kModelHaptWaist, kDeliveryCallback, true, true, 1, kMisfitNone,
     cli(2, 1, 1, 1), integrator(1, kStepGateDefault, kDecisionDefault, false, false)},
};

void put_i16(std::vector<uint8_t>& out, double value, float lsb) {
  double q = std::round(value / lsb);
  q = q > INT16_MAX ? INT16_MAX : (q < INT16_MIN ? INT16_MIN : q);
  const auto v = static_cast<uint16_t>(static_cast<int16_t>(q));
  out.push_back(static_cast<uint8_t>(v & 0xFF));
  out.push_back(static_cast<uint8_t>(v >> 8));
}

uint8_t op_byte(Op kind, Step step) { return static_cast<uint8_t>(kind | step << kOpStepShift); }

bool encode(const Seed& seed, std::vector<uint8_t>& out, std::string* error) {
  sim::SimSettings settings;
  settings.imu_rate_hz = kRatesHz[seed.rate_index];
  settings.baro_rate_hz = seed.baro_rate_hz;
  settings.mag = seed.imu_op == kOpImu9;
  settings.duration_s = seed.duration_s;
  sim::MotionSimulator simulator;
  if (!simulator.init(seed.scenario, settings, error)) return false;
  const bool use_mag = seed.imu_op == kOpImu9;
  out.push_back(static_cast<uint8_t>((seed.nominal_rate ? seed.rate_index : 0) | (use_mag ? 0x08 : 0) | 0x10 |
                                     seed.delivery << 5 | (seed.c_api ? 0x80 : 0)));
  out.push_back(static_cast<uint8_t>(seed.model | seed.misfit << 2));
  out.push_back(static_cast<uint8_t>(seed.rate_index));
  out.push_back(static_cast<uint8_t>(seed.start_index));
  out.push_back(seed.cli_options);
  out.push_back(seed.integrator);
  sim::SimFrame f;
  while (simulator.next(f)) {
    if (f.imu) {
      out.push_back(op_byte(seed.imu_op, kStepExact));
      for (int i = 0; i < 3; ++i) put_i16(out, f.row.accel_mps2[i], kLsbAccelMps2);
      if (seed.imu_op != kOpAccel) {
        for (int i = 0; i < 3; ++i) put_i16(out, f.row.gyro_rps[i], kLsbGyroRps);
      }
      if (seed.imu_op == kOpImu9) {
        for (int i = 0; i < 3; ++i) put_i16(out, f.row.mag_ut[i], kLsbMagUt);
      }
    }
    if (f.baro) {
      out.push_back(op_byte(kOpBaro, kStepMicro));
      put_i16(out, f.row.pressure_hpa - kPressureOffsetHpa, kLsbPressureHpa);
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  int index = 0;
  for (const Seed& seed : kSeeds) {
    std::vector<uint8_t> bytes;
    std::string error;
    if (!encode(seed, bytes, &error)) {
      std::fprintf(stderr, "%s: %s: %s\n", argv[0], seed.scenario, error.c_str());
      return 1;
    }
    const std::string path = std::string(argv[1]) + "/seed" + std::to_string(index++) + "_" + seed.scenario;
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size() ||
        std::fclose(file) != 0) {
      std::perror(path.c_str());
      return 1;
    }
  }
  return 0;
}

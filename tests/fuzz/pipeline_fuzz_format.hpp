// The byte format pipeline_fuzz decodes into a stream of engine calls, shared
// with the seed writer (pipeline_fuzz_seeds.cpp) so that the seeds and the
// decoder cannot drift apart.
//
// Input: a 6-byte header, then records until the bytes run out.
//   header[0]: bits 0-2 PipelineSettings::imu_rate_hz (kRatesHz index; 0 =
//              measure it), bit 3 use the magnetometer, bit 4 emit REST and
//              MOTION, bits 5-6 delivery (kDelivery*), bit 7 through the C API
//              (kinema.h) instead of MotionEngine.
//   header[1]: bits 0-1 the activity model (kModel*), bits 2-5 how it is
//              made not to fit (kMisfit*: 0 = it fits).
//   header[2]: the stream's sample period (kRatesHz index, modulo).
//   header[3]: the first time stamp (kStartTimesUs index, modulo).
//   header[4]: the CLI's detector options (`kinema events`,
//              apps/kinema/detector_options.cpp), each an index into a table
//              whose entry 0 is the default and whose others are both ends of
//              the option's range: bits 0-1 --height-m (kUserHeightsM),
//              bits 2-3 --gesture-sensitivity (kGestureSensitivities),
//              bits 4-5 --floor-height (kFloorHeightsM), bits 6-7
//              --activity-every (kActivityEveryS).
//   header[5]: a firmware integrator's settings (motion_engine.hpp), at the
//              ends of their documented ranges: bits 0-1 the reference
//              pressure (kReferencePressuresHpa; the C API's too), bits 2-3
//              the step detector's walking gate (kStepGate*), bits 4-5 the
//              activity decision (kDecision*), bit 6 the attitude filter's
//              slow loop on every sample without latency compensation
//              (slow_loop_rate_hz 0, latency_compensation_periods 0), bit 7
//              the other ends (rate_relearn_gaps 0 = never,
//              max_floor_events_per_sample 1, no gyroscope bias estimation,
//              the step detector's early and swing starts off).
//   The C API path (header[0] bit 7) takes what kinema_config has: the rate,
//   the magnetometer, REST / MOTION, the model and the reference pressure;
//   the other settings stay at their defaults there.
//   A header of zeros past header[3] is every setting at its default.
// Record: one op byte, then its payload.
//   op bits 0-2 kind (kOp*), bit 3 one value is replaced by a hostile one
//   (a following byte: bits 0-3 which value, bits 4-7 kHostile index),
//   bits 4-7 how far the clock moves before the sample (kStep*).
//   Payloads are little-endian int16 scaled by the kLsb* constants:
//   kOpImu6 accel[3] gyro[3]; kOpImu9 accel gyro mag; kOpAccel accel;
//   kOpBaro pressure (kPressureOffsetHpa + value x kLsbPressureHpa);
//   kOpRate one byte (kRatesHz index, modulo): the stream's new period;
//   kOpReset, kOpFinish: none; kOpRepeat one byte n: the last IMU sample
//   again n + 1 times, one period apart.
//   kStepAbsolute is followed by 8 bytes: the new time stamp, int64.
// An input pushes at most kMaxPushes samples (the rest is ignored): the
// engine's work is bounded per sample, not per stream, and a few repeat ops
// would otherwise make hours of stream from a few bytes (review9: 11,683
// samples, 1.6 h at 2 Hz, every window through all 4 MLP members, took 9 s
// under the sanitizers, the run's timeout).
#pragma once
#include <cstdint>

namespace kinema::fuzz {

enum Op : uint8_t { kOpImu6, kOpImu9, kOpAccel, kOpBaro, kOpRate, kOpReset, kOpFinish, kOpRepeat };
constexpr uint8_t kOpKindMask = 0x07;
constexpr uint8_t kOpHostileBit = 0x08;
constexpr int kOpStepShift = 4;

enum Delivery : uint8_t {
  kDeliveryPollEach,  ///< poll after every call
  kDeliveryCallback,  ///< events through the callback
  kDeliveryPollRare,  ///< poll every kRarePollCalls calls: the queue overflows
  kDeliveryPollSmall, ///< poll after every call, a few events at a time
};
constexpr int kRarePollCalls = 97;

enum ModelChoice : uint8_t { kModelNone, kModelHaptWaist, kModelSpswPhone, kModelSpswWatch };

/// Ways a model can fail to fit the features (header[1] bits 2-5).
enum Misfit : uint8_t {
  kMisfitNone,
  kMisfitRateZero,
  kMisfitRateNaN,
  kMisfitRateHuge,
  kMisfitRateTiny,
  kMisfitWindowZero,
  kMisfitWindowHuge,
  kMisfitWindowNaN,
  kMisfitHopZero,
  kMisfitHopHuge,
  kMisfitHopNegative,
  kMisfitFeatureCount,
  kMisfitVersion,
  kMisfitClassCount,
  kMisfitStrideHuge,
  kMisfitConfirmHuge,
};

/// Clock steps before a sample (op bits 4-7), in the stream's periods unless said.
enum Step : uint8_t {
  kStepJitterFirst = 0,  ///< 0..7: one period, jittered by (index - 4) x 5 %
  kStepExact = 4,
  kStepJitterLast = 7,
  kStepDouble = 8,       ///< two periods
  kStepGap = 9,          ///< 5.5 periods: a gap at the nominal rate
  kStepSame = 10,        ///< the same time stamp again
  kStepBack = 11,        ///< one period back
  kStepMicro = 12,       ///< 1 us
  kStepLongGap = 13,     ///< 2 s
  kStepHugeJump = 14,    ///< 2^40 us (12.7 days)
  kStepAbsolute = 15,    ///< an int64 follows
};

constexpr float kRatesHz[] = {0.0f, 1.0f, 12.5f, 25.0f, 50.0f, 100.0f, 200.0f, 1000.0f,
                              10000.0f, 5.0f, 400.0f, 285.7f, 2.0f, 33.3f, 3000.0f, 150.0f};
constexpr int kRateCount = sizeof(kRatesHz) / sizeof(kRatesHz[0]);
/// The stream period when the header picks rate 0 (unset), Hz.
constexpr float kDefaultStreamRateHz = 100.0f;

constexpr int64_t kStartTimesUs[] = {
    0,
    1000000,
    -5000000,
    INT64_MAX - 10000000,  // 10 s before the end of time
    INT64_MIN + 1,
    1700000000000000,      // a wall clock (2023)
    (int64_t{1} << 62) - 10000001,  // 10 s before the engine's latest stamp (kMaxTimeStampUs)
    -1,
    -(int64_t{1} << 62) + 1,        // the engine's earliest stamp
    INT64_MAX / 2,
};
constexpr int kStartTimeCount = sizeof(kStartTimesUs) / sizeof(kStartTimesUs[0]);

// header[4]: the CLI options' tables (entry 0 the default; then the ends of
// the ranges detector_options.cpp takes).
constexpr float kUserHeightsM[] = {1.70f, 0.5f, 2.5f, 1.0f};
constexpr float kGestureSensitivities[] = {1.0f, 0.25f, 4.0f, 2.0f};
/// 0: VerticalMotionSettings' "<= 0 counts no floors".
constexpr float kFloorHeightsM[] = {3.0f, 2.0f, 10.0f, 0.0f};
/// 0: only on changes (the default); the option's range is 0.1-3600 s.
constexpr float kActivityEveryS[] = {0.0f, 0.1f, 3600.0f, 1.0f};

// header[5]: the integrator's settings.
/// AltitudeSettings::reference_pressure_hpa: ISA, the ends of its range
/// (the pipeline's plausible readings), a deep low.
constexpr float kReferencePressuresHpa[] = {1013.25f, 100.0f, 1200.0f, 950.0f};
enum StepGate : uint8_t {
  kStepGateDefault,
  kStepGateShortest,  ///< min_regular_steps = resume_regular_steps = 2, signal kVertical
  kStepGateLongest,   ///< min_regular_steps = resume_regular_steps = kMaxRun - 1, signal kMagnitude
  kStepGateWide,      ///< min_regular_steps kMaxRun - 1, resume_regular_steps 2, signal kAuto
};
enum Decision : uint8_t {
  kDecisionDefault,
  kDecisionQuickest,  ///< confirm 1, no smoothing, every hop, no transitions, every MLP member
  kDecisionSlowest,   ///< confirm 255, kMaxSmoothingWindows, every 255 hops
  kDecisionSmoothed,  ///< the model's confirm and stride, kMaxSmoothingWindows
};
constexpr uint8_t kAttitudeEverySampleBit = 0x40;
constexpr uint8_t kStreamEndsBit = 0x80;

constexpr int kMaxPushes = 2048;

constexpr float kLsbAccelMps2 = 0.01f;   ///< +-327 m/s^2
constexpr float kLsbGyroRps = 0.0025f;   ///< +-82 rad/s
constexpr float kLsbMagUt = 0.05f;       ///< +-1638 uT
constexpr float kLsbPressureHpa = 0.01f; ///< +-327 hPa
constexpr float kPressureOffsetHpa = 1013.25f;

/// Values a hostile byte puts in place of one reading (filled by the decoder:
/// NaN, infinities, the float limits, denormals, far out of range).
constexpr int kHostileCount = 16;
/// Hostile value slots: accel 0-2, gyro 3-5, mag 6-8, pressure 9 (any other
/// index: the time stamp is replaced by INT64_MAX or INT64_MIN).
constexpr int kHostilePressureSlot = 9;

}  // namespace kinema::fuzz

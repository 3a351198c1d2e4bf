// The byte format pipeline_fuzz decodes into a stream of engine calls, shared
// with the seed writer (pipeline_fuzz_seeds.cpp) so that the seeds and the
// decoder cannot drift apart.
//
// Input: a 4-byte header, then records until the bytes run out.
//   header[0]: bits 0-2 PipelineSettings::imu_rate_hz (kRatesHz index; 0 =
//              measure it), bit 3 use the magnetometer, bit 4 emit REST and
//              MOTION, bits 5-6 delivery (kDelivery*), bit 7 through the C API
//              (kinema.h) instead of MotionEngine.
//   header[1]: bits 0-1 the activity model (kModel*), bits 2-5 how it is
//              made not to fit (kMisfit*: 0 = it fits).
//   header[2]: the stream's sample period (kRatesHz index, modulo).
//   header[3]: the first time stamp (kStartTimesUs index, modulo).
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

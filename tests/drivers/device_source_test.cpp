// The device streams and DeviceSource on simulated chips: time stamps from
// data-ready edges, polling without a line, a barometer interleaved, and the
// faults: FIFO overflow, EIO, a chip that disappears and comes back, a sensor
// that stops, a data-ready line that fails, giving up. Samples that arrived
// are kept, time stays monotonic, and the pipeline sees GAPs for the holes.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "drivers/bmp280/bmp280.hpp"
#include "drivers/mpu6050/mpu6050.hpp"
#include "drivers/source/device_source.hpp"
#include "drivers/source/register_streams.hpp"
#include "engine/pipeline.hpp"
#include "tests/drivers/fake_data_ready.hpp"

namespace kinema {
namespace {

using source::SourceError;
using source::SourceItem;

constexpr int64_t kStartUs = 5000000;
constexpr int64_t kDrdyLatencyUs = 30;

/// An MPU-6050 (+ BMP280) on a simulated bus, a fake data-ready line, a manual clock.
struct Rig {
  source::ManualClock clock{kStartUs};
  test::InvensenseSim imu_sim{test::mpu6050_layout(), clock, test::wave_motion()};
  test::Bmp280Sim baro_sim{clock, test::wave_motion()};
  test::SimBus* bus = nullptr;       // owned by the IMU stream
  test::SimBus* baro_bus = nullptr;  // owned by the barometer stream
  test::FakeDataReady* drdy = nullptr;
  std::unique_ptr<source::DeviceSource> source;

  explicit Rig(bool with_drdy = true, bool with_baro = false, source::StreamSettings settings = {}) {
    clock.on_advance = [this](int64_t t) { imu_sim.sync(t); };
    auto b = std::make_unique<test::SimBus>();
    bus = b.get();
    bus->attach(0x68, &imu_sim);
    auto chip = std::make_unique<mpu6050::Mpu6050>(*bus, 0x68, clock);
    std::unique_ptr<gpio::DataReady> line;
    if (with_drdy) {
      auto d = std::make_unique<test::FakeDataReady>(clock, imu_sim, kDrdyLatencyUs);
      drdy = d.get();
      line = std::move(d);
    }
    source::ImuChipConfig cfg;
    cfg.rate_hz = 100.0f;
    auto imu = std::make_unique<source::RegisterImuStream>("MPU-6050 sim", std::move(b), std::move(chip),
                                                           std::move(line), cfg, clock, settings);
    std::unique_ptr<source::DeviceStream> baro;
    if (with_baro) {
      auto bb = std::make_unique<test::SimBus>();
      baro_bus = bb.get();
      baro_bus->attach(0x76, &baro_sim);
      auto bchip = std::make_unique<bmp280::Bmp280>(*baro_bus, 0x76, clock);
      baro = std::make_unique<source::PolledBaroStream>("BMP280 sim", std::move(bb), std::move(bchip), 25.0f,
                                                        clock, settings);
    }
    source = std::make_unique<source::DeviceSource>(std::move(imu), std::move(baro), clock);
  }

  /// Items until `pred` says stop or `max` items.
  std::vector<SourceItem> take(size_t max, const std::function<bool(const SourceItem&)>& stop = nullptr) {
    std::vector<SourceItem> out;
    SourceItem it;
    while (out.size() < max && source->next(it)) {
      out.push_back(it);
      if (stop && stop(it)) break;
    }
    return out;
  }
};

std::vector<SourceItem> of_kind(const std::vector<SourceItem>& items, SourceItem::Kind k) {
  std::vector<SourceItem> out;
  for (const SourceItem& i : items) {
    if (i.kind == k) out.push_back(i);
  }
  return out;
}

size_t count_code(const std::vector<SourceItem>& items, SourceError code) {
  return static_cast<size_t>(std::count_if(items.begin(), items.end(), [&](const SourceItem& i) {
    return i.kind == SourceItem::Kind::kIssue && i.issue.code == code;
  }));
}

void expect_monotonic(const std::vector<SourceItem>& items) {
  std::map<SourceItem::Kind, int64_t> last;
  for (const SourceItem& i : items) {
    if (i.kind == SourceItem::Kind::kIssue) continue;
    if (last.count(i.kind)) {
      EXPECT_GT(i.t_us(), last[i.kind]);
    }
    last[i.kind] = i.t_us();
  }
}

TEST(DeviceSource, SamplesAreTimedByTheDataReadyEdges) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  r.imu_sim.produced_us.clear();
  const auto items = r.take(200);
  const auto imu = of_kind(items, SourceItem::Kind::kImu);
  ASSERT_EQ(imu.size(), 200u);
  // Sample i was produced at produced_us[i]; its edge came kDrdyLatencyUs later.
  const int64_t origin = kStartUs;
  for (size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(imu[i].imu.t_us, r.imu_sim.produced_us[i] + kDrdyLatencyUs - origin);
    const test::Motion m = test::wave_motion();
    EXPECT_NEAR(imu[i].imu.accel_mps2.x, m.accel_mps2(r.imu_sim.produced_us[i] * 1e-6).x, 0.002f);
  }
  EXPECT_FLOAT_EQ(r.source->imu_rate_hz(), 100.0f);
  expect_monotonic(items);
}

TEST(DeviceSource, WithoutALineItPollsAndSpacesSamplesAtThePeriod) {
  Rig r(false);
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  const auto imu = of_kind(r.take(300), SourceItem::Kind::kImu);
  ASSERT_EQ(imu.size(), 300u);
  for (size_t i = 1; i < imu.size(); ++i) {
    const int64_t dt = imu[i].imu.t_us - imu[i - 1].imu.t_us;
    EXPECT_GE(dt, 1);
    // Polling times the newest sample at the read: spacing is the period,
    // with a jump of at most one poll interval (20 ms) between reads.
    EXPECT_LE(dt, 10000 + 20000);
  }
  expect_monotonic(r.take(50));
}

TEST(DeviceSource, BarometerIsInterleavedInTimeOrder) {
  Rig r(true, true);
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  const auto items = r.take(1200);
  const auto baro = of_kind(items, SourceItem::Kind::kBaro);
  const auto imu = of_kind(items, SourceItem::Kind::kImu);
  ASSERT_GT(baro.size(), 20u);
  // 26.1 Hz barometer against 100 Hz IMU.
  EXPECT_NEAR(static_cast<double>(baro.size()) / imu.size(), 0.261, 0.03);
  const test::Motion m = test::wave_motion();
  for (const SourceItem& b : baro) {
    // Read at its time stamp: the true pressure then, to the ADC's resolution.
    EXPECT_NEAR(b.baro.pressure_hpa, m.pressure_hpa((b.baro.t_us + kStartUs) * 1e-6), 0.005);
  }
  int64_t last = INT64_MIN / 2;
  for (const SourceItem& i : items) {
    EXPECT_GE(i.t_us(), last - 10000);  // in order up to one IMU batch
    last = std::max(last, i.t_us());
  }
  expect_monotonic(items);
}

TEST(DeviceSource, OverflowIsReportedAndTheEngineSeesAGap) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  auto items = r.take(100);
  // The reader falls behind (the process was descheduled): 2 s without reads.
  r.clock.advance(2000000);
  const auto more = r.take(100);
  items.insert(items.end(), more.begin(), more.end());
  ASSERT_EQ(count_code(items, SourceError::kFifoOverflow), 1u);
  const auto issue = std::find_if(items.begin(), items.end(), [](const SourceItem& i) {
    return i.kind == SourceItem::Kind::kIssue;
  });
  EXPECT_GE(issue->issue.lost_us, 2000000);
  EXPECT_EQ(of_kind(items, SourceItem::Kind::kImu).size(), 199u);
  expect_monotonic(items);
  // Through the pipeline: one GAP for the hole, no sample refused.
  Pipeline p;
  size_t gaps = 0;
  for (const SourceItem& i : items) {
    if (i.kind == SourceItem::Kind::kImu) {
      EXPECT_TRUE(p.push_imu(i.imu));
    }
  }
  Event ev[64];
  size_t n;
  while ((n = p.poll(ev, 64)) > 0) {
    for (size_t k = 0; k < n; ++k) gaps += ev[k].cls == EventClass::kGap;
  }
  EXPECT_EQ(gaps, 1u);
  EXPECT_EQ(p.stats().rejected, 0u);
}

TEST(DeviceSource, EioIsReportedRetriedAndTheSamplesBeforeItAreKept) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  auto items = r.take(50);
  r.bus->fail_next(1, EIO);
  const auto more = r.take(100);
  items.insert(items.end(), more.begin(), more.end());
  EXPECT_EQ(count_code(items, SourceError::kIoError), 1u);
  EXPECT_GE(of_kind(items, SourceItem::Kind::kImu).size(), 140u);
  EXPECT_EQ(r.imu_sim.device_resets, 2u);  // re-initialised after the error
  expect_monotonic(items);
}

TEST(DeviceSource, AChipThatDisappearsIsRetriedWithBackoffAndComesBack) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  auto items = r.take(20);
  r.bus->unplugged = true;
  std::vector<int64_t> lost_at_us;  // clock time of each device_lost report
  SourceItem it;
  while (lost_at_us.size() < 4 && r.source->next(it)) {
    items.push_back(it);
    if (it.kind == SourceItem::Kind::kIssue && it.issue.code == SourceError::kDeviceLost) {
      lost_at_us.push_back(r.clock.now_us());
    }
  }
  ASSERT_EQ(lost_at_us.size(), 4u);
  // Waits between attempts double: 100 ms, 200 ms, 400 ms (BackoffSettings defaults).
  EXPECT_EQ(lost_at_us[1] - lost_at_us[0], 100000);
  EXPECT_EQ(lost_at_us[2] - lost_at_us[1], 200000);
  EXPECT_EQ(lost_at_us[3] - lost_at_us[2], 400000);
  r.bus->unplugged = false;
  const auto after = r.take(50);
  EXPECT_EQ(of_kind(after, SourceItem::Kind::kImu).size(), 50u);
  items.insert(items.end(), after.begin(), after.end());
  EXPECT_EQ(of_kind(items, SourceItem::Kind::kImu).size(), 70u);
  for (const SourceItem& i : items) {
    if (i.kind == SourceItem::Kind::kIssue) {
      EXPECT_NE(i.issue.message.find("no acknowledge"), std::string::npos);
    }
  }
  expect_monotonic(items);
}

TEST(DeviceSource, ASensorThatStopsIsStalledAndReopened) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  auto items = r.take(30);
  r.imu_sim.stopped = true;
  const auto stalled = r.take(1);
  ASSERT_EQ(stalled.size(), 1u);
  EXPECT_EQ(stalled[0].issue.code, SourceError::kStalled);
  EXPECT_EQ(stalled[0].issue.t_us, items.back().t_us());
  r.imu_sim.stopped = false;
  const auto after = r.take(20);
  EXPECT_EQ(of_kind(after, SourceItem::Kind::kImu).size(), 20u);
  EXPECT_GT(after.front().t_us(), items.back().t_us() + 250000);  // the hole is in the times
}

TEST(DeviceSource, AStuckFifoIsOneErrorThenTheDeviceIsReopened) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  auto items = r.take(30);
  r.imu_sim.stuck_fifo_bytes = 240;  // cleared by the device reset a reopen does
  const auto more = r.take(200, [](const SourceItem& i) { return i.kind == SourceItem::Kind::kImu; });
  items.insert(items.end(), more.begin(), more.end());
  const auto after = r.take(30);
  items.insert(items.end(), after.begin(), after.end());
  // Every read in between saw the stuck FIFO: reported once, then stalled and reopened.
  EXPECT_EQ(count_code(items, SourceError::kBadData), 1u);
  EXPECT_EQ(count_code(items, SourceError::kStalled), 1u);
  EXPECT_EQ(r.imu_sim.device_resets, 2u);
  EXPECT_EQ(of_kind(items, SourceItem::Kind::kImu).size(), 61u);  // kept before, none decoded from it, back after
  for (const SourceItem& i : of_kind(items, SourceItem::Kind::kImu)) {
    EXPECT_GT(i.imu.accel_mps2.z, 9.0f);  // no 0xFF pattern decoded as data
  }
  expect_monotonic(items);
}

TEST(DeviceSource, AFailingLineIsReopenedAndAHopelessDeviceGivesUp) {
  source::StreamSettings s;
  s.backoff.max_attempts = 3;
  Rig r(true, false, s);
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  r.take(10);
  r.drdy->fail_next = true;
  const auto after = r.take(11);
  EXPECT_EQ(count_code(after, SourceError::kIoError), 1u);
  EXPECT_EQ(r.drdy->opens, 2);
  r.bus->unplugged = true;
  const auto rest = r.take(100);
  EXPECT_EQ(count_code(rest, SourceError::kGaveUp), 1u);
  SourceItem it;
  EXPECT_FALSE(r.source->next(it));
  EXPECT_NE(r.source->error().find("gave up"), std::string::npos);
}

TEST(DeviceSource, StartFailsFastWhenNothingAnswers) {
  Rig r;
  r.bus->unplugged = true;
  std::string error;
  EXPECT_FALSE(r.source->start(error));
  EXPECT_NE(error.find("no acknowledge"), std::string::npos) << error;
}

TEST(DeviceSource, StopRequestEndsNext) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.source->start(error)) << error;
  r.take(5);
  r.source->request_stop();
  SourceItem it;
  size_t drained = 0;
  while (r.source->next(it)) ++drained;  // what was already read is still handed out
  EXPECT_LT(drained, 100u);
  EXPECT_TRUE(r.source->error().empty());
}

TEST(DeviceSpec, MalformedSpecsAreUsageErrors) {
  source::DeviceSpec s;
  for (const char* bad : {"usb:1", "i2c:/dev/i2c-1", "i2c:/dev/i2c-1:0x200", "iio:0,rate", "iio:0,speed=3"}) {
    s.imu = bad;
    const source::DeviceOpenResult r = source::open_device_source(s);
    EXPECT_EQ(r.source, nullptr) << bad;
    EXPECT_TRUE(r.bad_spec) << bad << ": " << r.error;
  }
  s.imu = "i2c:/nonexistent/i2c-9:0x68";
  const source::DeviceOpenResult r = source::open_device_source(s);
  EXPECT_EQ(r.source, nullptr);
  EXPECT_FALSE(r.bad_spec);
  EXPECT_NE(r.error.find("No such file"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace kinema

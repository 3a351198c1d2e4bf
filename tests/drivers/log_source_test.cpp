// A labelled log through the SampleSource interface: the same samples as the
// CLI's replay, magnetometer rows riding on the next IMU sample, malformed
// rows as issues with their line, and the rate from the metadata.
#include <gtest/gtest.h>

#include "drivers/source/log_source.hpp"

namespace kinema {
namespace {

using source::SourceItem;

TEST(LogSampleSource, RowsBecomeSamplesAndBadRowsIssues) {
  const std::string log =
      "# format: kinema-log 1\n"
      "# rate_hz: 50\n"
      "t,ax,ay,az,gx,gy,gz,mx,my,mz,p\n"
      "0.00,0,0,9.8,0,0,0,,,,1000.5\n"
      "0.01,,,,,,,20,0,-40,\n"
      "0.02,0.1,0,9.8,0,0,0.5,,,,\n"
      "0.03,abc,0,9.8,0,0,0,,,,\n"
      "0.04,0.2,0,9.8,0,0,0,,,,\n";
  source::LogSampleSource src;
  ASSERT_TRUE(src.open_memory(log, "mem.csv"));
  EXPECT_FLOAT_EQ(src.imu_rate_hz(), 50.0f);
  EXPECT_TRUE(src.has_mag());
  std::vector<SourceItem> items;
  SourceItem it;
  while (src.next(it)) items.push_back(it);
  ASSERT_EQ(items.size(), 5u);
  EXPECT_EQ(items[0].kind, SourceItem::Kind::kBaro);
  EXPECT_FLOAT_EQ(items[0].baro.pressure_hpa, 1000.5f);
  EXPECT_EQ(items[1].kind, SourceItem::Kind::kImu);
  EXPECT_FALSE(items[1].imu.has_mag);
  EXPECT_EQ(items[2].kind, SourceItem::Kind::kImu);
  EXPECT_EQ(items[2].imu.t_us, 20000);
  ASSERT_TRUE(items[2].imu.has_mag);  // the mag-only row rode along
  EXPECT_FLOAT_EQ(items[2].imu.mag_ut.z, -40.0f);
  EXPECT_FLOAT_EQ(items[2].imu.gyro_rps.z, 0.5f);
  EXPECT_EQ(items[3].kind, SourceItem::Kind::kIssue);
  EXPECT_EQ(items[3].issue.code, source::SourceError::kMalformedRow);
  EXPECT_EQ(items[3].issue.line, 7u);
  EXPECT_EQ(items[3].issue.t_us, 20000);
  EXPECT_EQ(items[4].imu.t_us, 40000);
  EXPECT_EQ(src.stats().skipped, 1u);
  EXPECT_EQ(src.stats().imu_samples, 3u);
  EXPECT_EQ(src.stats().baro_samples, 1u);
  EXPECT_TRUE(src.error().empty());
}

TEST(LogSampleSource, MissingFileFails) {
  source::LogSampleSource src;
  EXPECT_FALSE(src.open("/nonexistent/kinema.csv"));
  EXPECT_FALSE(src.error().empty());
}

}  // namespace
}  // namespace kinema

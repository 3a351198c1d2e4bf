// Data-ready lines: the polling fallback, libgpiod's exceptions kept inside
// GpiodDataReady, and a real edge through the kernel's gpio-sim module where
// it is available (it needs CONFIG_GPIO_SIM, configfs and root; elsewhere the
// test skips and says why). The fake edge source used by the stream tests is
// tests/drivers/fake_data_ready.hpp.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "drivers/gpio/data_ready.hpp"
#include "drivers/gpio/gpiod_data_ready.hpp"
#include "drivers/iio/iio_device.hpp"
#include "drivers/source/clock.hpp"

namespace kinema {
namespace {

namespace fs = std::filesystem;

TEST(GpioLineSpec, Parses) {
  std::string chip;
  unsigned line = 0;
  ASSERT_TRUE(gpio::parse_line_spec("gpiochip0:17", chip, line));
  EXPECT_EQ(chip, "gpiochip0");
  EXPECT_EQ(line, 17u);
  ASSERT_TRUE(gpio::parse_line_spec("/dev/gpiochip4:5", chip, line));
  EXPECT_EQ(chip, "/dev/gpiochip4");
  for (const char* bad : {"", "gpiochip0", "gpiochip0:", ":4", "gpiochip0:x1"}) {
    EXPECT_FALSE(gpio::parse_line_spec(bad, chip, line)) << bad;
  }
}

TEST(PollingDataReady, FiresOnItsBeat) {
  source::ManualClock clock(1000);
  gpio::PollingDataReady poll(clock, 10000);
  std::string error;
  ASSERT_TRUE(poll.open(error));
  std::vector<int64_t> t;
  EXPECT_EQ(poll.wait(100000, t, error), gpio::WaitResult::kReady);  // due at once
  EXPECT_EQ(poll.wait(100000, t, error), gpio::WaitResult::kReady);
  EXPECT_EQ(poll.wait(3000, t, error), gpio::WaitResult::kTimeout);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], 1000);
  EXPECT_EQ(t[1], 11000);
  EXPECT_EQ(clock.now_us(), 14000);
  EXPECT_FALSE(poll.edges_are_samples());
}

TEST(GpiodDataReady, AMissingChipIsAnErrorNotAnException) {
  gpio::GpiodDataReady line("kinema-no-such-chip", 3);
  std::string error;
  EXPECT_FALSE(line.open(error));
  EXPECT_NE(error.find("kinema-no-such-chip:3"), std::string::npos) << error;
  std::vector<int64_t> t;
  EXPECT_EQ(line.wait(1000, t, error), gpio::WaitResult::kError);
  std::string list_error;
  (void)gpio::list_gpio_chips(list_error);  // must not throw, with or without chips
}

/// gpio-sim (Documentation/admin-guide/gpio/gpio-sim.rst): a chip made in
/// configfs whose lines are driven by writing "pull-up"/"pull-down".
class GpioSim {
 public:
  static constexpr const char* kConfigfs = "/sys/kernel/config/gpio-sim";
  bool create(std::string& why) {
    if (!fs::exists(kConfigfs)) {
      // gpio-sim is configured through configfs: without it in the kernel
      // (a VM kernel built without CONFIG_CONFIGFS_FS and modules) there is
      // nothing to load.
      std::string filesystems;
      iio::read_text("/proc/filesystems", filesystems);
      if (filesystems.find("configfs") == std::string::npos) {
        why = "this kernel has no configfs (/proc/filesystems), which gpio-sim needs";
        return false;
      }
      if (std::system("modprobe gpio-sim >/dev/null 2>&1") != 0 || !fs::exists(kConfigfs)) {
        why = std::string(kConfigfs) + " is absent (modprobe gpio-sim failed: no module, or not root)";
        return false;
      }
    }
    dir_ = std::string(kConfigfs) + "/kinema_test_" + std::to_string(::getpid());
    std::error_code ec;
    fs::create_directory(dir_, ec);
    fs::create_directory(dir_ + "/bank0", ec);
    if (ec || iio::write_text(dir_ + "/bank0/num_lines", "8") != 0 || iio::write_text(dir_ + "/live", "1") != 0) {
      why = "could not create a gpio-sim chip under " + dir_;
      return false;
    }
    iio::read_trimmed(dir_ + "/bank0/chip_name", chip_);
    iio::read_trimmed(dir_ + "/dev_name", dev_);
    return !chip_.empty();
  }
  ~GpioSim() {
    if (dir_.empty()) return;
    iio::write_text(dir_ + "/live", "0");
    std::error_code ec;
    fs::remove(dir_ + "/bank0", ec);
    fs::remove(dir_, ec);
  }
  const std::string& chip() const { return chip_; }
  bool pull(unsigned line, bool up) {
    return iio::write_text("/sys/devices/platform/" + dev_ + "/" + chip_ + "/sim_gpio" + std::to_string(line) + "/pull",
                           up ? "pull-up" : "pull-down") == 0;
  }

 private:
  std::string dir_, chip_, dev_;
};

TEST(GpiodDataReady, RisingEdgesFromTheKernelGpioSimulator) {
  GpioSim sim;
  std::string why;
  if (!sim.create(why)) GTEST_SKIP() << "gpio-sim not available here: " << why;
  gpio::GpiodDataReady line(sim.chip(), 3);
  std::string error;
  ASSERT_TRUE(line.open(error)) << error;
  source::SystemClock clock;
  const int64_t before = clock.now_us();
  std::vector<int64_t> edges;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(sim.pull(3, true));
    ASSERT_TRUE(sim.pull(3, false));  // falling edges are not asked for
  }
  while (edges.size() < 3) {
    ASSERT_EQ(line.wait(1000000, edges, error), gpio::WaitResult::kReady) << error;
  }
  const int64_t after = clock.now_us();
  ASSERT_EQ(edges.size(), 3u);
  for (size_t i = 0; i < edges.size(); ++i) {
    EXPECT_GE(edges[i], before);  // CLOCK_MONOTONIC, the base of SystemClock
    EXPECT_LE(edges[i], after);
    if (i > 0) {
      EXPECT_GT(edges[i], edges[i - 1]);
    }
  }
}

}  // namespace
}  // namespace kinema

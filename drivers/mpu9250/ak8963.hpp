// kinema — AK8963 magnetometer (inside the MPU-9250), read over the host bus
// in bypass mode: continuous 100 Hz, 16-bit, fuse-ROM sensitivity adjustment,
// axes turned into the MPU-9250's accelerometer frame.
#pragma once
#include <string>

#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/clock.hpp"
#include "engine/vec3.hpp"

namespace kinema::ak8963 {

class Ak8963 {
 public:
  Ak8963(i2c::I2cBus& bus, source::Clock& clock);
  /// WIA check, soft reset, fuse ROM read, continuous mode 2.
  bool init(std::string& error);
  /// kOk with `mag_ut` set when a new reading was ready; kNotReady when not;
  /// kBadData for a magnetic overflow (HOFL: the reading is dropped).
  source::ChipStatus read(Vec3& mag_ut, std::string& error);

 private:
  i2c::RegisterDevice dev_;
  source::Clock& clock_;
  Vec3 adjust_{1.0f, 1.0f, 1.0f};
};

}  // namespace kinema::ak8963

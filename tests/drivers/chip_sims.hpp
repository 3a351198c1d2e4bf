// Register-level simulators of the chips kinema drives, on a simulated I2C
// bus, for the driver tests: reset values, FIFOs that fill with a known
// motion as a ManualClock advances, overflow, clear-on-read status, and
// faults (NACK / EIO, a chip that disappears, a sensor that stops producing).
// They model what the datasheets say the chips do; the drivers are written
// against the same datasheets, so a register the two read differently shows
// up as a failing test.
#pragma once
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <initializer_list>
#include <map>
#include <vector>

#include "drivers/bmp280/bmp280_compensation.hpp"
#include "drivers/bmp388/bmp388_compensation.hpp"
#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/source/clock.hpp"
#include "engine/vec3.hpp"

namespace kinema::test {

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;

/// Motion fed to the simulated sensors: SI values at time t (s, clock time).
struct Motion {
  std::function<Vec3(double t_s)> accel_mps2 = [](double) { return Vec3(0, 0, static_cast<float>(kG)); };
  std::function<Vec3(double t_s)> gyro_rps = [](double) { return Vec3(); };
  std::function<Vec3(double t_s)> mag_ut = [](double) { return Vec3(20, 0, -40); };
  std::function<double(double t_s)> pressure_hpa = [](double) { return 1000.0; };
};

/// A slow, smooth known motion: 1 m/s^2 and 1 rad/s sinusoids at 0.5 Hz.
inline Motion wave_motion() {
  Motion m;
  m.accel_mps2 = [](double t) {
    return Vec3(static_cast<float>(std::sin(kPi * t)), static_cast<float>(0.5 * std::cos(kPi * t)),
                static_cast<float>(kG));
  };
  m.gyro_rps = [](double t) {
    return Vec3(static_cast<float>(0.2 * std::cos(kPi * t)), 0.1f, static_cast<float>(std::sin(kPi * t)));
  };
  m.pressure_hpa = [](double t) { return 1000.0 - 0.1 * t; };  // rising ~0.8 m/s
  return m;
}

class SimChip {
 public:
  virtual ~SimChip() = default;
  /// Burst read from `reg`; returns 0 or -errno.
  virtual int read(uint8_t reg, uint8_t* out, size_t n) = 0;
  /// data[0] is the register, the rest the bytes written from there on.
  virtual int write(const uint8_t* data, size_t n) = 0;
  /// Answers on the bus (the AK8963 only behind the MPU-9250's bypass).
  virtual bool visible() const { return true; }
};

class SimBus final : public i2c::I2cBus {
 public:
  void attach(uint8_t address, SimChip* chip) { chips_[address] = chip; }
  /// The chip at `address` stops answering (NACK).
  void detach(uint8_t address) { chips_.erase(address); }
  std::string name() const override { return "sim-i2c"; }
  /// The next `n` transfers fail with -err.
  void fail_next(int n, int err = EIO) {
    fail_count_ = n;
    fail_errno_ = err;
  }
  /// Every transfer NACKs (the chip was unplugged) while true.
  bool unplugged = false;
  uint64_t transfers = 0;

 protected:
  int do_transfer(uint8_t address, const uint8_t* write, size_t write_len, uint8_t* read,
                  size_t read_len) override {
    ++transfers;
    if (fail_count_ > 0) {
      --fail_count_;
      return -fail_errno_;
    }
    auto it = chips_.find(address);
    if (unplugged || it == chips_.end() || !it->second->visible()) return -ENXIO;
    if (read_len == 0) return it->second->write(write, write_len);
    if (write_len != 1) return -EINVAL;
    return it->second->read(write[0], read, read_len);
  }

 private:
  std::map<uint8_t, SimChip*> chips_;
  int fail_count_ = 0;
  int fail_errno_ = EIO;
};

// ---------------------------------------------------------------------------
/// InvenSense accelerometer/gyroscope with a FIFO: MPU-6050, MPU-9250 and
/// (with register banks) ICM-20948, told apart by a register layout.
struct InvensenseLayout {
  bool banked = false;          ///< ICM-20948: REG_BANK_SEL at 0x7F
  uint8_t who_am_i_reg, who_am_i;
  uint8_t pwr_mgmt_1, pwr_mgmt_1_reset;
  uint8_t user_ctrl, user_fifo_en, user_fifo_reset;  ///< fifo_reset 0 = separate FIFO_RST register
  uint8_t fifo_rst_reg;         ///< ICM: FIFO_RST
  uint8_t fifo_en_reg, fifo_en_accel_gyro;
  uint8_t fifo_count_h, fifo_count_h_mask, fifo_rw;
  uint8_t status_reg, status_overflow_bit, status_drdy_reg, status_drdy_bit;
  uint16_t fifo_bytes;
  uint8_t int_pin_cfg;
  // rate: base / (1 + div) with div in (bank, reg)
  uint8_t rate_bank, rate_div_reg;
  double rate_base_hz;
  uint8_t accel_cfg_bank, accel_cfg_reg, gyro_cfg_bank, gyro_cfg_reg;
  int fs_shift;
};

inline InvensenseLayout mpu6050_layout() {
  InvensenseLayout l{};
  l.who_am_i_reg = 0x75; l.who_am_i = 0x68;
  l.pwr_mgmt_1 = 0x6B; l.pwr_mgmt_1_reset = 0x40;
  l.user_ctrl = 0x6A; l.user_fifo_en = 0x40; l.user_fifo_reset = 0x04;
  l.fifo_en_reg = 0x23; l.fifo_en_accel_gyro = 0x78;
  l.fifo_count_h = 0x72; l.fifo_count_h_mask = 0xFF; l.fifo_rw = 0x74;
  l.status_reg = 0x3A; l.status_overflow_bit = 0x10; l.status_drdy_reg = 0x3A; l.status_drdy_bit = 0x01;
  l.fifo_bytes = 1024;
  l.int_pin_cfg = 0x37;
  l.rate_div_reg = 0x19; l.rate_base_hz = 1000.0;
  l.accel_cfg_reg = 0x1C; l.gyro_cfg_reg = 0x1B; l.fs_shift = 3;
  return l;
}

inline InvensenseLayout mpu9250_layout() {
  InvensenseLayout l = mpu6050_layout();
  l.who_am_i = 0x71;
  l.pwr_mgmt_1_reset = 0x01;
  l.fifo_bytes = 512;
  return l;
}

inline InvensenseLayout icm20948_layout() {
  InvensenseLayout l{};
  l.banked = true;
  l.who_am_i_reg = 0x00; l.who_am_i = 0xEA;
  l.pwr_mgmt_1 = 0x06; l.pwr_mgmt_1_reset = 0x41;
  l.user_ctrl = 0x03; l.user_fifo_en = 0x40; l.user_fifo_reset = 0;
  l.fifo_rst_reg = 0x68;
  l.fifo_en_reg = 0x67; l.fifo_en_accel_gyro = 0x1E;
  l.fifo_count_h = 0x70; l.fifo_count_h_mask = 0x1F; l.fifo_rw = 0x72;
  l.status_reg = 0x1B; l.status_overflow_bit = 0x01; l.status_drdy_reg = 0x1A; l.status_drdy_bit = 0x01;
  l.fifo_bytes = 512;
  l.int_pin_cfg = 0x0F;
  l.rate_bank = 2; l.rate_div_reg = 0x00; l.rate_base_hz = 1100.0;
  l.accel_cfg_bank = 2; l.accel_cfg_reg = 0x14; l.gyro_cfg_bank = 2; l.gyro_cfg_reg = 0x01; l.fs_shift = 1;
  return l;
}

class InvensenseSim final : public SimChip {
 public:
  static constexpr float kAccelRangesG[4] = {2, 4, 8, 16};
  static constexpr float kGyroRangesDps[4] = {250, 500, 1000, 2000};

  InvensenseSim(const InvensenseLayout& layout, source::ManualClock& clock, Motion motion)
      : l_(layout), clock_(clock), motion_(std::move(motion)) {
    power_on_reset();
  }

  /// Called by the clock: produce the samples due up to now.
  void sync(int64_t now_us) {
    while (running() && next_sample_us_ <= now_us) {
      produce(next_sample_us_);
      next_sample_us_ += period_us();
    }
    if (!running()) next_sample_us_ = now_us + period_us();
  }

  int read(uint8_t reg, uint8_t* out, size_t n) override {
    sync(clock_.now_us());
    uint8_t a = reg;
    for (size_t i = 0; i < n; ++i) {
      if (a == l_.fifo_rw && bank_ == 0) {
        ++fifo_reads_;
        if (fifo_.empty() || stuck_fifo_bytes > 0) {
          out[i] = 0xFF;  // reading an empty FIFO returns a stale 0xFF pattern
        } else {
          out[i] = fifo_.front();
          fifo_.pop_front();
        }
        continue;  // FIFO_R_W does not auto-increment
      }
      const size_t count = stuck_fifo_bytes > 0 ? stuck_fifo_bytes : fifo_.size();
      if (a == l_.fifo_count_h && bank_ == 0) {
        out[i] = static_cast<uint8_t>((count >> 8) & l_.fifo_count_h_mask);
      } else if (a == l_.fifo_count_h + 1 && bank_ == 0) {
        out[i] = static_cast<uint8_t>(count & 0xFF);
      } else {
        out[i] = reg_at(a);
        // Status registers are cleared when read.
        if (bank_ == 0 && (a == l_.status_reg || a == l_.status_drdy_reg)) reg_at(a) = 0;
        if (l_.banked && bank_ == 0 && a == kI2cMstStatus) reg_at(a) = 0;
      }
      ++a;
    }
    return 0;
  }

  int write(const uint8_t* data, size_t n) override {
    sync(clock_.now_us());
    uint8_t a = data[0];
    for (size_t i = 1; i < n; ++i, ++a) write_reg(a, data[i]);
    return 0;
  }

  // --- test hooks --------------------------------------------------------
  /// ICM-20948: the chip on its auxiliary I2C bus (the AK09916), reached by
  /// its I2C master; null = nothing answers there.
  SimChip* aux = nullptr;
  bool stopped = false;          ///< the sensor stops producing samples
  /// A stuck FIFO: FIFO_COUNT reads this many bytes whatever is read or
  /// reset, FIFO_R_W the empty pattern; 0 = working. A device reset clears it
  /// when stuck_until_reset.
  size_t stuck_fifo_bytes = 0;
  bool stuck_until_reset = true;
  bool misalign_next = false;    ///< push one stray byte into the FIFO
  std::function<void(int64_t t_us)> on_sample;  ///< data-ready pulse
  std::deque<int64_t> produced_us;              ///< time of every sample produced
  uint64_t fifo_resets = 0, device_resets = 0, fifo_reads_ = 0;
  uint8_t reg_value(uint8_t bank, uint8_t a) const { return regs_[bank][a]; }
  double rate_hz() const { return l_.rate_base_hz / (1 + reg_of(l_.rate_bank, l_.rate_div_reg)); }
  size_t fifo_size() const { return fifo_.size(); }
  int64_t next_sample_us() const { return next_sample_us_; }
  bool bypass() const { return (regs_[0][l_.int_pin_cfg] & 0x02) != 0; }
  /// Time on the auxiliary bus: the sample tick being produced, else now.
  int64_t bus_time_us() const { return produce_t_us_ >= 0 ? produce_t_us_ : clock_.now_us(); }

 private:
  // ICM-20948 I2C master registers (DS-000189 bank 0 / bank 3).
  static constexpr uint8_t kI2cMstStatus = 0x17, kExtSensData00 = 0x3B, kFifoEn1 = 0x66;
  static constexpr uint8_t kSlv0Addr = 0x03, kSlv0Reg = 0x04, kSlv0Ctrl = 0x05;
  static constexpr uint8_t kSlv4Addr = 0x13, kSlv4Reg = 0x14, kSlv4Ctrl = 0x15, kSlv4Do = 0x16, kSlv4Di = 0x17;

  uint8_t& reg_at(uint8_t a) { return regs_[l_.banked ? bank_ : 0][a]; }

  /// The I2C master's work at one sample tick: a pending SLV4 transaction,
  /// then SLV0's read into EXT_SLV_SENS_DATA; a NACK sets its status bit.
  void run_i2c_master() {
    if (!l_.banked || !(regs_[0][l_.user_ctrl] & 0x20)) return;
    uint8_t* r3 = regs_[3];
    const auto on_aux = [&](uint8_t addr) { return aux != nullptr && (addr & 0x7F) == 0x0C; };
    if (r3[kSlv4Ctrl] & 0x80) {
      int rc = -ENXIO;
      if (on_aux(r3[kSlv4Addr])) {
        if (r3[kSlv4Addr] & 0x80) {
          rc = aux->read(r3[kSlv4Reg], &r3[kSlv4Di], 1);
        } else {
          const uint8_t d[2] = {r3[kSlv4Reg], r3[kSlv4Do]};
          rc = aux->write(d, 2);
        }
      }
      regs_[0][kI2cMstStatus] |= rc == 0 ? 0x40 : 0x10;  // I2C_SLV4_DONE / I2C_SLV4_NACK
      r3[kSlv4Ctrl] &= 0x7F;
    }
    if ((r3[kSlv0Ctrl] & 0x80) && (r3[kSlv0Addr] & 0x80)) {
      const size_t n = r3[kSlv0Ctrl] & 0x0F;
      uint8_t buf[16];
      // A slave that does not answer leaves the old bytes in place.
      if (on_aux(r3[kSlv0Addr]) && aux->read(r3[kSlv0Reg], buf, n) == 0) {
        std::memcpy(&regs_[0][kExtSensData00], buf, n);
      } else {
        regs_[0][kI2cMstStatus] |= 0x01;  // I2C_SLV0_NACK
      }
    }
  }
  /// Bytes of EXT_SLV_SENS_DATA that go into each FIFO frame.
  size_t ext_fifo_bytes() const {
    return l_.banked && (regs_[0][kFifoEn1] & 0x01) && (regs_[3][kSlv0Ctrl] & 0x80) ? (regs_[3][kSlv0Ctrl] & 0x0F)
                                                                                    : 0;
  }
  uint8_t reg_of(uint8_t bank, uint8_t a) const { return regs_[l_.banked ? bank : 0][a]; }
  int64_t period_us() const { return static_cast<int64_t>(std::llround(1e6 / rate_hz())); }
  bool running() const {
    const bool asleep = (regs_[0][l_.pwr_mgmt_1] & 0x40) != 0;
    return !asleep && !stopped;
  }

  void power_on_reset() {
    std::memset(regs_, 0, sizeof regs_);
    regs_[0][l_.who_am_i_reg] = l_.who_am_i;
    regs_[0][l_.pwr_mgmt_1] = l_.pwr_mgmt_1_reset;
    bank_ = 0;
    fifo_.clear();
    next_sample_us_ = clock_.now_us() + period_us();
  }

  void write_reg(uint8_t a, uint8_t v) {
    if (l_.banked && a == 0x7F) {
      bank_ = (v >> 4) & 0x3;
      return;
    }
    if (a == l_.who_am_i_reg && bank_ == 0) return;  // read-only
    if (bank_ == 0 && a == l_.pwr_mgmt_1 && (v & 0x80)) {
      ++device_resets;
      if (stuck_until_reset) stuck_fifo_bytes = 0;
      power_on_reset();
      return;
    }
    if (bank_ == 0 && a == l_.user_ctrl && l_.user_fifo_reset != 0 && (v & l_.user_fifo_reset)) {
      fifo_.clear();
      ++fifo_resets;
      v = static_cast<uint8_t>(v & ~l_.user_fifo_reset);  // self-clearing
    }
    if (bank_ == 0 && l_.user_fifo_reset == 0 && a == l_.fifo_rst_reg && (v & 0x1F)) {
      fifo_.clear();
      ++fifo_resets;
    }
    const bool wakes = bank_ == 0 && a == l_.pwr_mgmt_1 && !(v & 0x40) && (reg_at(a) & 0x40);
    reg_at(a) = v;
    if (wakes) next_sample_us_ = clock_.now_us() + period_us();
  }

  static void put16(std::deque<uint8_t>& f, double counts) {
    const double c = std::max(-32768.0, std::min(32767.0, std::round(counts)));
    const uint16_t u = static_cast<uint16_t>(static_cast<int16_t>(c));
    f.push_back(static_cast<uint8_t>(u >> 8));
    f.push_back(static_cast<uint8_t>(u & 0xFF));
  }

  void produce(int64_t t_us) {
    produce_t_us_ = t_us;
    produced_us.push_back(t_us);
    regs_[0][l_.status_drdy_reg] |= l_.status_drdy_bit;
    run_i2c_master();
    const bool fifo_on = (regs_[0][l_.user_ctrl] & l_.user_fifo_en) &&
                         (regs_[0][l_.fifo_en_reg] & l_.fifo_en_accel_gyro) == l_.fifo_en_accel_gyro;
    if (fifo_on) {
      const size_t ext = ext_fifo_bytes();
      if (fifo_.size() + 12 + ext > l_.fifo_bytes) {
        // Full: the oldest frame is overwritten and the overflow flagged.
        for (size_t i = 0; i < 12 + ext; ++i) fifo_.pop_front();
        regs_[0][l_.status_reg] |= l_.status_overflow_bit;
      }
      const double t = t_us * 1e-6;
      const int afs = (reg_of(l_.accel_cfg_bank, l_.accel_cfg_reg) >> l_.fs_shift) & 3;
      const int gfs = (reg_of(l_.gyro_cfg_bank, l_.gyro_cfg_reg) >> l_.fs_shift) & 3;
      const double a_lsb = 32768.0 / (kAccelRangesG[afs] * kG);
      const double g_lsb = 32768.0 / (kGyroRangesDps[gfs] * kPi / 180.0);
      const Vec3 a = motion_.accel_mps2(t), g = motion_.gyro_rps(t);
      put16(fifo_, a.x * a_lsb); put16(fifo_, a.y * a_lsb); put16(fifo_, a.z * a_lsb);
      put16(fifo_, g.x * g_lsb); put16(fifo_, g.y * g_lsb); put16(fifo_, g.z * g_lsb);
      for (size_t i = 0; i < ext; ++i) fifo_.push_back(regs_[0][kExtSensData00 + i]);
      if (misalign_next) {
        fifo_.push_back(0xAA);
        misalign_next = false;
      }
    }
    if (on_sample) on_sample(t_us);
    produce_t_us_ = -1;
  }

  InvensenseLayout l_;
  source::ManualClock& clock_;
  Motion motion_;
  uint8_t regs_[4][128];
  uint8_t bank_ = 0;
  std::deque<uint8_t> fifo_;
  int64_t next_sample_us_ = 0;
  int64_t produce_t_us_ = -1;
};

// ---------------------------------------------------------------------------
/// AK8963 at 0x0C, visible only with the MPU-9250's bypass on.
class Ak8963Sim final : public SimChip {
 public:
  static constexpr uint8_t kAsa[3] = {0xB0, 0xB4, 0xA5};  ///< fuse-ROM values of a sample part
  Ak8963Sim(const InvensenseSim& host, source::ManualClock& clock, Motion motion)
      : host_(host), clock_(clock), motion_(std::move(motion)) {}
  bool visible() const override { return host_.bypass(); }
  bool overflow_next = false;

  int read(uint8_t reg, uint8_t* out, size_t n) override {
    update();
    for (size_t i = 0; i < n; ++i) {
      const uint8_t a = static_cast<uint8_t>(reg + i);
      if (a == 0x00) out[i] = 0x48;
      else if (a == 0x02) out[i] = drdy_ ? 0x01 : 0x00;
      else if (a >= 0x03 && a <= 0x08) out[i] = data_[a - 0x03];
      else if (a == 0x09) {
        out[i] = static_cast<uint8_t>(0x10 | (hofl_ ? 0x08 : 0));
        drdy_ = false;  // reading ST2 ends the read
      } else if (a == 0x0A) out[i] = cntl1_;
      else if (a >= 0x10 && a <= 0x12) out[i] = cntl1_ == 0x0F ? kAsa[a - 0x10] : 0;
      else out[i] = 0;
    }
    return 0;
  }
  int write(const uint8_t* data, size_t n) override {
    if (n >= 2 && data[0] == 0x0A) cntl1_ = data[1];
    if (n >= 2 && data[0] == 0x0B && (data[1] & 1)) cntl1_ = 0;
    return 0;
  }

 private:
  void update() {
    if (cntl1_ != 0x16) return;
    const int64_t now = clock_.now_us();
    constexpr int64_t kPeriodUs = 10000;  // continuous mode 2: 100 Hz
    if (now - last_us_ < kPeriodUs) return;
    last_us_ = now;
    // Device frame -> magnetometer frame (PS-MPU-9250A-01 §9.1): mx = y, my = x, mz = -z.
    const Vec3 m = motion_.mag_ut(now * 1e-6);
    const double v[3] = {m.y, m.x, -m.z};
    for (int i = 0; i < 3; ++i) {
      const double adj = (kAsa[i] - 128.0) / 256.0 + 1.0;
      const int16_t c = static_cast<int16_t>(std::lround(v[i] / (0.15 * adj)));
      data_[2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(c) & 0xFF);
      data_[2 * i + 1] = static_cast<uint8_t>(static_cast<uint16_t>(c) >> 8);
    }
    hofl_ = overflow_next;
    overflow_next = false;
    drdy_ = true;
  }
  const InvensenseSim& host_;
  source::ManualClock& clock_;
  Motion motion_;
  uint8_t cntl1_ = 0;
  uint8_t data_[6] = {};
  bool drdy_ = false, hofl_ = false;
  int64_t last_us_ = -1000000;
};

// ---------------------------------------------------------------------------
/// AK09916 on the ICM-20948's auxiliary bus (InvensenseSim::aux): WIA1/WIA2,
/// continuous modes 1..4 on its own clock, ST1 DRDY / DOR, ST2 HOFL, data
/// released by reading ST2, CNTL3 soft reset.
class Ak09916Sim final : public SimChip {
 public:
  /// `now_us`: the time on the auxiliary bus (the host's sample tick while its
  /// I2C master runs, InvensenseSim::bus_time_us).
  Ak09916Sim(std::function<int64_t()> now_us, Motion motion) : now_us_(std::move(now_us)), motion_(std::move(motion)) {}
  bool answering = true;       ///< false: every transfer NACKs
  bool overflow_next = false;  ///< the next measurement overflows (HOFL)
  uint64_t soft_resets = 0;
  uint8_t mode() const { return mode_; }
  std::vector<int64_t> measured_us;  ///< time of every measurement

  int read(uint8_t reg, uint8_t* out, size_t n) override {
    if (!answering) return -ENXIO;
    update();
    for (size_t i = 0; i < n; ++i) {
      const uint8_t a = static_cast<uint8_t>(reg + i);
      uint8_t v = 0;
      if (a == 0x00) v = 0x48;
      if (a == 0x01) v = 0x09;
      if (a == 0x10) v = static_cast<uint8_t>((drdy_ ? 0x01 : 0) | (dor_ ? 0x02 : 0));
      if (a >= 0x11 && a <= 0x16) v = data_[a - 0x11];
      if (a == 0x18) {
        v = hofl_ ? 0x08 : 0x00;
        drdy_ = dor_ = false;  // reading ST2 ends the read
      }
      if (a == 0x31) v = mode_;
      out[i] = v;
    }
    return 0;
  }
  int write(const uint8_t* data, size_t n) override {
    if (!answering) return -ENXIO;
    if (n < 2) return 0;
    if (data[0] == 0x31) {
      mode_ = data[1];
      next_us_ = now_us_() + period_us();
    }
    if (data[0] == 0x32 && (data[1] & 1)) {
      ++soft_resets;
      mode_ = 0;
      drdy_ = dor_ = hofl_ = false;
    }
    return 0;
  }

 private:
  int64_t period_us() const {
    switch (mode_) {
      case 0x02: return 100000;
      case 0x04: return 50000;
      case 0x06: return 20000;
      case 0x08: return 10000;
      default: return 0;
    }
  }
  void update() {
    const int64_t p = period_us();
    if (p == 0) return;
    const int64_t now = now_us_();
    while (next_us_ <= now) {
      if (drdy_) dor_ = true;  // the previous measurement was never read
      drdy_ = true;
      measured_us.push_back(next_us_);
      // Device frame -> magnetometer frame (DS-000189 §12): mx = x, my = -y, mz = -z.
      const Vec3 m = motion_.mag_ut(next_us_ * 1e-6);
      const double v[3] = {m.x, -m.y, -m.z};
      for (int i = 0; i < 3; ++i) {
        const auto c = static_cast<int16_t>(std::lround(v[i] / 0.15));
        data_[2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(c) & 0xFF);
        data_[2 * i + 1] = static_cast<uint8_t>(static_cast<uint16_t>(c) >> 8);
      }
      hofl_ = overflow_next;
      overflow_next = false;
      next_us_ += p;
    }
  }
  std::function<int64_t()> now_us_;
  Motion motion_;
  uint8_t mode_ = 0;
  uint8_t data_[6] = {};
  bool drdy_ = false, dor_ = false, hofl_ = false;
  int64_t next_us_ = 0;
};

// ---------------------------------------------------------------------------
/// The BMP280 datasheet's example part (§3.12): its trimming parameters.
inline bmp280::Calibration bmp280_example_calibration() {
  bmp280::Calibration c;
  c.dig_t1 = 27504; c.dig_t2 = 26435; c.dig_t3 = -1000;
  c.dig_p1 = 36477; c.dig_p2 = -10685; c.dig_p3 = 3024; c.dig_p4 = 2855; c.dig_p5 = 140;
  c.dig_p6 = -7; c.dig_p7 = 15500; c.dig_p8 = -14600; c.dig_p9 = 6000;
  return c;
}

/// The datasheet's floating-point formula (BST-BMP280-DS001 §8.1), for the
/// simulator: independent of the integer code under test.
inline double bmp280_pressure_double(const bmp280::Calibration& c, int32_t adc_t, int32_t adc_p) {
  double var1 = (adc_t / 16384.0 - c.dig_t1 / 1024.0) * c.dig_t2;
  double var2 = ((adc_t / 131072.0 - c.dig_t1 / 8192.0) * (adc_t / 131072.0 - c.dig_t1 / 8192.0)) * c.dig_t3;
  const double t_fine = static_cast<int32_t>(var1 + var2);
  var1 = t_fine / 2.0 - 64000.0;
  var2 = var1 * var1 * c.dig_p6 / 32768.0;
  var2 = var2 + var1 * c.dig_p5 * 2.0;
  var2 = var2 / 4.0 + c.dig_p4 * 65536.0;
  var1 = (c.dig_p3 * var1 * var1 / 524288.0 + c.dig_p2 * var1) / 524288.0;
  var1 = (1.0 + var1 / 32768.0) * c.dig_p1;
  double p = 1048576.0 - adc_p;
  p = (p - var2 / 4096.0) * 6250.0 / var1;
  var1 = c.dig_p9 * p * p / 2147483648.0;
  var2 = p * c.dig_p8 / 32768.0;
  return p + (var1 + var2 + c.dig_p7) / 16.0;
}

class Bmp280Sim final : public SimChip {
 public:
  static constexpr int32_t kAdcT = 519888;  ///< the example's 25.08 degC
  Bmp280Sim(source::ManualClock& clock, Motion motion) : clock_(clock), motion_(std::move(motion)) { reset(); }
  int nvm_busy_reads = 2;  ///< status.im_update stays 1 for this many reads after a reset
  uint8_t chip_id = 0x58;
  double last_true_hpa = 0.0;

  int read(uint8_t reg, uint8_t* out, size_t n) override {
    for (size_t i = 0; i < n; ++i) out[i] = byte_at(static_cast<uint8_t>(reg + i));
    return 0;
  }
  int write(const uint8_t* data, size_t n) override {
    if (n < 2) return 0;
    if (data[0] == 0xE0 && data[1] == 0xB6) reset();
    if (data[0] == 0xF4) ctrl_ = data[1];
    if (data[0] == 0xF5) config_ = data[1];
    return 0;
  }
  uint8_t ctrl() const { return ctrl_; }
  uint8_t config() const { return config_; }

 private:
  void reset() {
    ctrl_ = config_ = 0;
    busy_left_ = nvm_busy_reads;
    measured_ = false;
  }
  int32_t adc_p_for(double hpa) const {
    // The pressure falls as adc_P rises; bisect the §8.1 formula.
    const bmp280::Calibration c = bmp280_example_calibration();
    int32_t lo = 0, hi = (1 << 20) - 1;
    while (hi - lo > 1) {
      const int32_t mid = (lo + hi) / 2;
      (bmp280_pressure_double(c, kAdcT, mid) / 100.0 > hpa ? lo : hi) = mid;
    }
    return lo;
  }
  uint8_t byte_at(uint8_t a) {
    const bmp280::Calibration c = bmp280_example_calibration();
    const uint16_t words[12] = {c.dig_t1, static_cast<uint16_t>(c.dig_t2), static_cast<uint16_t>(c.dig_t3),
                                c.dig_p1, static_cast<uint16_t>(c.dig_p2), static_cast<uint16_t>(c.dig_p3),
                                static_cast<uint16_t>(c.dig_p4), static_cast<uint16_t>(c.dig_p5),
                                static_cast<uint16_t>(c.dig_p6), static_cast<uint16_t>(c.dig_p7),
                                static_cast<uint16_t>(c.dig_p8), static_cast<uint16_t>(c.dig_p9)};
    if (a >= 0x88 && a < 0x88 + 24) {
      const uint16_t w = words[(a - 0x88) / 2];
      return (a - 0x88) % 2 == 0 ? static_cast<uint8_t>(w & 0xFF) : static_cast<uint8_t>(w >> 8);
    }
    if (a == 0xD0) return chip_id;
    if (a == 0xF3) {
      if (busy_left_ > 0) {
        --busy_left_;
        return 0x01;
      }
      return 0x00;
    }
    if (a == 0xF4) return ctrl_;
    if (a == 0xF5) return config_;
    if (a >= 0xF7 && a <= 0xFC) {
      if ((ctrl_ & 0x03) != 0x03) return a == 0xF7 || a == 0xFA ? 0x80 : 0x00;  // no measurement: 0x80000
      if (a == 0xF7) {
        last_true_hpa = motion_.pressure_hpa(clock_.now_us() * 1e-6);
        latched_p_ = adc_p_for(last_true_hpa);
      }
      const int32_t v = a <= 0xF9 ? latched_p_ : kAdcT;
      const int k = (a - 0xF7) % 3;
      return k == 0 ? static_cast<uint8_t>(v >> 12) : k == 1 ? static_cast<uint8_t>((v >> 4) & 0xFF)
                                                           : static_cast<uint8_t>((v & 0xF) << 4);
    }
    return 0;
  }
  source::ManualClock& clock_;
  Motion motion_;
  uint8_t ctrl_ = 0, config_ = 0;
  int busy_left_ = 0;
  bool measured_ = false;
  int32_t latched_p_ = 0;
};

// ---------------------------------------------------------------------------
class Bmp388Sim final : public SimChip {
 public:
  /// NVM coefficients of a plausible part, 0x31..0x45 little-endian.
  static bmp388::NvmCalibration nvm() {
    bmp388::NvmCalibration n;
    n.t1 = 27600; n.t2 = 19200; n.t3 = -7;
    n.p1 = 5600; n.p2 = 2400; n.p3 = 35; n.p4 = 0; n.p5 = 25000; n.p6 = 30000; n.p7 = 3; n.p8 = -6;
    n.p9 = 16000; n.p10 = 10; n.p11 = -60;
    return n;
  }
  static constexpr uint32_t kAdcT = 8400000;
  Bmp388Sim(source::ManualClock& clock, Motion motion) : clock_(clock), motion_(std::move(motion)) {}
  bool conf_error = false;
  bool drdy = true;
  double last_true_hpa = 0.0;
  // FIFO (BST-BMP388-DS001 §3.6): frames written at every measurement of
  // normal mode, on the chip's own clock.
  bool config_change_next = false;  ///< write a config-change frame before the next measurement
  bool config_error_next = false;   ///< write a config-error frame instead of the next measurement
  bool garbage_next = false;        ///< write a byte no header has before the next measurement
  double oscillator_scale = 1.0;    ///< the chip's periods are this many nominal ones (1.01: 1 % slow)
  bool stopped = false;             ///< the sensor stops measuring (answers, but no new frames)
  uint64_t fifo_flushes = 0;
  std::vector<int64_t> measured_us;    ///< time of every FIFO measurement
  std::vector<double> measured_hpa;    ///< its true pressure
  size_t fifo_size() const { return fifo_.size(); }
  uint8_t fifo_config_1() const { return fifo_cfg1_; }

  /// Measurements due up to `now_us` (the clock calls it).
  void sync(int64_t now_us) {
    if ((pwr_ & 0x30) != 0x30) return;
    const auto period = static_cast<int64_t>(std::llround(static_cast<double>(int64_t{5000} << (odr_ & 0x1F)) *
                                                          oscillator_scale));
    while (next_meas_us_ <= now_us) {
      if (!stopped) measure(next_meas_us_);
      next_meas_us_ += period;
    }
  }

  int read(uint8_t reg, uint8_t* out, size_t n) override {
    sync(clock_.now_us());
    if (reg == 0x14) {  // FIFO_DATA: a burst stays on it
      for (size_t i = 0; i < n; ++i) out[i] = pop_fifo();
      return 0;
    }
    uint8_t bytes[21];
    const bmp388::NvmCalibration c = nvm();
    const uint16_t w[] = {c.t1, c.t2};
    bytes[0] = w[0] & 0xFF; bytes[1] = w[0] >> 8; bytes[2] = w[1] & 0xFF; bytes[3] = w[1] >> 8;
    bytes[4] = static_cast<uint8_t>(c.t3);
    auto put = [&](int at, uint16_t v) { bytes[at] = v & 0xFF; bytes[at + 1] = static_cast<uint8_t>(v >> 8); };
    put(5, static_cast<uint16_t>(c.p1)); put(7, static_cast<uint16_t>(c.p2));
    bytes[9] = static_cast<uint8_t>(c.p3); bytes[10] = static_cast<uint8_t>(c.p4);
    put(11, c.p5); put(13, c.p6);
    bytes[15] = static_cast<uint8_t>(c.p7); bytes[16] = static_cast<uint8_t>(c.p8);
    put(17, static_cast<uint16_t>(c.p9));
    bytes[19] = static_cast<uint8_t>(c.p10); bytes[20] = static_cast<uint8_t>(c.p11);
    for (size_t i = 0; i < n; ++i) {
      const uint8_t a = static_cast<uint8_t>(reg + i);
      uint8_t v = 0;
      if (a == 0x00) v = 0x50;
      if (a == 0x02) v = conf_error && (pwr_ & 0x30) == 0x30 ? 0x04 : 0x00;
      if (a == 0x03) v = static_cast<uint8_t>(0x10 | ((pwr_ & 0x30) == 0x30 && drdy ? 0x60 : 0));
      if (a >= 0x04 && a <= 0x09) {
        if (a == 0x04) {
          last_true_hpa = motion_.pressure_hpa(clock_.now_us() * 1e-6);
          latched_p_ = adc_p_for(last_true_hpa);
        }
        const uint32_t val = a <= 0x06 ? latched_p_ : kAdcT;
        v = static_cast<uint8_t>(val >> (8 * ((a - 0x04) % 3)));
      }
      if (a >= 0x31 && a <= 0x45) v = bytes[a - 0x31];
      if (a == 0x1B) v = pwr_;
      if (a == 0x1C) v = osr_;
      if (a == 0x1D) v = odr_;
      if (a == 0x11) {
        v = int_status_;
        int_status_ = 0;  // cleared on read
      }
      if (a == 0x12) v = static_cast<uint8_t>(fifo_.size() & 0xFF);
      if (a == 0x13) v = static_cast<uint8_t>((fifo_.size() >> 8) & 0x01);
      if (a == 0x17) v = fifo_cfg1_;
      if (a == 0x18) v = fifo_cfg2_;
      out[i] = v;
    }
    return 0;
  }
  int write(const uint8_t* data, size_t n) override {
    if (n < 2) return 0;
    sync(clock_.now_us());
    if (data[0] == 0x7E && data[1] == 0xB6) {
      pwr_ = osr_ = odr_ = 0;
      fifo_cfg1_ = 0x02;  // reset value: stop_on_full set, FIFO off
      fifo_cfg2_ = 0x02;
      fifo_.clear();
    }
    if (data[0] == 0x7E && data[1] == 0xB0) {
      fifo_.clear();
      ++fifo_flushes;
    }
    if (data[0] == 0x1B) {
      const bool starts = (data[1] & 0x30) == 0x30 && (pwr_ & 0x30) != 0x30;
      pwr_ = data[1];
      if (starts) next_meas_us_ = clock_.now_us() + (int64_t{5000} << (odr_ & 0x1F));
    }
    if (data[0] == 0x1C) osr_ = data[1];
    if (data[0] == 0x1D) odr_ = data[1];
    if (data[0] == 0x17) fifo_cfg1_ = data[1];
    if (data[0] == 0x18) fifo_cfg2_ = data[1];
    return 0;
  }
  uint8_t osr() const { return osr_; }
  uint8_t odr() const { return odr_; }

 private:
  uint32_t adc_p_for(double hpa) const {
    // Monotonic over the range: bisect the §9.3 formula (this checks the
    // register path; the formula itself is the datasheet's).
    const bmp388::Calibration c = bmp388::scale_calibration(nvm());
    const double t = bmp388::compensate_temperature(c, kAdcT);
    const bool rising = bmp388::compensate_pressure(c, 1u << 23, t) > bmp388::compensate_pressure(c, 1u << 22, t);
    uint32_t lo = 0, hi = (1u << 24) - 1;
    while (hi - lo > 1) {
      const uint32_t mid = lo + (hi - lo) / 2;
      const bool above = bmp388::compensate_pressure(c, mid, t) / 100.0 > hpa;
      ((above == rising) ? hi : lo) = mid;
    }
    return lo;
  }
  static constexpr size_t kFifoBytes = 512;
  void push_frame(std::initializer_list<uint8_t> bytes) {
    if (fifo_.size() + bytes.size() > kFifoBytes) {
      int_status_ |= 0x02;  // ffull_int
      if (fifo_cfg1_ & 0x02) return;  // stop on full: the new frame is lost
      for (size_t i = 0; i < bytes.size() && !fifo_.empty(); ++i) fifo_.pop_front();
    }
    fifo_.insert(fifo_.end(), bytes);
  }
  void measure(int64_t t_us) {
    if (!(fifo_cfg1_ & 0x01)) return;
    if (config_change_next) push_frame({0x48, 0x00});
    config_change_next = false;
    if (garbage_next) push_frame({0x13});
    garbage_next = false;
    if (config_error_next) {
      push_frame({0x44, 0x00});
      config_error_next = false;
      return;
    }
    const double hpa = motion_.pressure_hpa(t_us * 1e-6);
    const uint32_t p = adc_p_for(hpa), t = kAdcT;
    const size_t before = fifo_.size();
    push_frame({0x94, static_cast<uint8_t>(t), static_cast<uint8_t>(t >> 8), static_cast<uint8_t>(t >> 16),
                static_cast<uint8_t>(p), static_cast<uint8_t>(p >> 8), static_cast<uint8_t>(p >> 16)});
    if (fifo_.size() != before) {
      measured_us.push_back(t_us);
      measured_hpa.push_back(hpa);
    }
    sensor_time_ = static_cast<uint32_t>(t_us / 40) & 0xFFFFFF;  // 25.6 kHz counter, 24 bit
  }
  uint8_t pop_fifo() {
    if (!fifo_.empty()) {
      const uint8_t b = fifo_.front();
      fifo_.pop_front();
      time_frame_left_ = (fifo_cfg1_ & 0x04) && fifo_.empty() ? 4 : 0;
      return b;
    }
    // Read past the last frame: the sensor-time frame once, then empty frames.
    if (time_frame_left_ > 0) {
      const int k = 4 - time_frame_left_--;
      return k == 0 ? 0xA0 : static_cast<uint8_t>(sensor_time_ >> (8 * (k - 1)));
    }
    return 0x80;
  }

  source::ManualClock& clock_;
  Motion motion_;
  uint8_t pwr_ = 0, osr_ = 0, odr_ = 0;
  uint8_t fifo_cfg1_ = 0x02, fifo_cfg2_ = 0x02, int_status_ = 0;
  uint32_t latched_p_ = 0;
  std::deque<uint8_t> fifo_;
  int64_t next_meas_us_ = 0;
  uint32_t sensor_time_ = 0;
  int time_frame_left_ = 0;
};

}  // namespace kinema::test

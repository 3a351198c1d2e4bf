#include "apps/kinema/device_input.hpp"

#include <csignal>
#include <cstdio>

#include "apps/kinema/commands.hpp"
#include "apps/kinema/json_writer.hpp"

namespace kinema::cli {

const char* const kDeviceOptionsHelp =
    "  --device SPEC      read a sensor on this machine instead of a file:\n"
    "                     iio:N or iio:NAME [,rate=HZ][,trigger=NAME]  (Linux IIO buffer)\n"
    "                     i2c:/dev/i2c-N:0xADDR [,chip=mpu6050|mpu9250|icm20948]\n"
    "                       [,rate=HZ][,accel_g=G][,gyro_dps=DPS][,bw=HZ][,mag=0]\n"
    "  --baro SPEC        barometer: iio:N (its buffer when it has an in_pressure\n"
    "                     scan element, else polled in_pressure_input) or\n"
    "                     i2c:/dev/i2c-N:0xADDR [,chip=bmp280|bmp388][,rate=HZ]\n"
    "  --drdy CHIP:LINE   data-ready interrupt line for an i2c IMU (gpiochip0:17);\n"
    "                     without it the FIFO is polled\n"
    "  --iio-root DIR     IIO sysfs root (default /sys/bus/iio/devices)\n"
    "  --dev-root DIR     where iio:deviceN nodes are (default /dev)\n"
    "  --duration S       stop after S seconds of samples (default: until Ctrl-C)\n"
    "  'kinema devices' lists what can be found.\n";

namespace {
source::SampleSource* g_source = nullptr;
extern "C" void on_stop_signal(int) {
  if (g_source != nullptr) g_source->request_stop();
}

/// The opened source, with Ctrl-C wired to request_stop() for its lifetime.
class SignalStoppedSource final : public source::SampleSource {
 public:
  explicit SignalStoppedSource(std::unique_ptr<source::SampleSource> inner) : inner_(std::move(inner)) {
    g_source = inner_.get();
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
  }
  ~SignalStoppedSource() override {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    g_source = nullptr;
  }
  bool next(source::SourceItem& item) override { return inner_->next(item); }
  void request_stop() override { inner_->request_stop(); }
  std::string name() const override { return inner_->name(); }
  std::string error() const override { return inner_->error(); }
  float imu_rate_hz() const override { return inner_->imu_rate_hz(); }
  bool has_mag() const override { return inner_->has_mag(); }
  const source::SourceStats& stats() const override { return inner_->stats(); }

 private:
  std::unique_ptr<source::SampleSource> inner_;
};
}  // namespace

bool take_device_args(Args& args, DeviceArgs& out, std::string& error) {
  out.present = args.value("device", out.spec.imu);
  const bool baro = args.value("baro", out.spec.baro);
  const bool drdy = args.value("drdy", out.spec.drdy);
  args.value("iio-root", out.spec.iio_sysfs_root);
  args.value("dev-root", out.spec.iio_dev_root);
  // --duration: a millisecond to about 30 years.
  if (!args.number("duration", {1e-3, 1e9, "s"}, out.duration_s)) {
    error = args.error();
    return false;
  }
  // A recording is read whole: --duration given with a FILE was ignored without a word.
  if (!out.present && (baro || drdy || out.duration_s > 0.0)) {
    error = "--baro, --drdy and --duration need --device";
    return false;
  }
  return args.error().empty() || (error = args.error(), false);
}

std::unique_ptr<source::SampleSource> open_cli_device(const DeviceArgs& args, const char* command, int& exit_code) {
  source::DeviceOpenResult r = source::open_device_source(args.spec);
  if (!r.source) {
    std::fprintf(stderr, "%s: %s\n", command, r.error.c_str());
    exit_code = r.bad_spec ? kExitUsage : kExitBadInput;
    return nullptr;
  }
  exit_code = kExitOk;
  return std::make_unique<SignalStoppedSource>(std::move(r.source));
}

bool open_cli_input(const DeviceArgs& args, const std::string& path, const char* command,
                    log::LabelledLogReader& reader, std::unique_ptr<source::SampleSource>& dev, int& exit_code) {
  if (args.present) {
    dev = open_cli_device(args, command, exit_code);
    return dev != nullptr;
  }
  if (!reader.open(path)) {
    std::fprintf(stderr, "%s: %s\n", command, reader.error().c_str());
    exit_code = kExitBadInput;
    return false;
  }
  exit_code = kExitOk;
  return true;
}

bool DurationLimit::keep_going(int64_t t_us) {
  if (limit_us_ <= 0) return true;
  if (!started_) {
    started_ = true;
    first_us_ = t_us;
  }
  return t_us - first_us_ < limit_us_;
}

void write_issue_json(const source::SourceIssue& issue) {
  JsonLine line;
  line.str("class", "ERROR").time("t", issue.t_us).time("t_emit", issue.t_us)
      .str("sensor", sensor_name(issue.sensor)).str("code", source::source_error_name(issue.code));
  if (issue.line > 0) line.integer("line", static_cast<int64_t>(issue.line));
  if (issue.lost_us > 0) line.time("lost_s", issue.lost_us);
  line.str("message", issue.message);
  line.write();
}

}  // namespace kinema::cli

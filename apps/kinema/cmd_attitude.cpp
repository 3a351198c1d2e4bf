// `kinema attitude`: the fused attitude per IMU sample, as CSV.
#include <cstdio>
#include <string>

#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/replay.hpp"
#include "engine/attitude.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema attitude [--6d] [FILE|-]\n"
    "\n"
    "Writes CSV to stdout, one row per IMU sample, t exactly as in the input:\n"
    "  t,qw,qx,qy,qz,gravx,gravy,gravz,linx,liny,linz,azimuth,pitch,roll\n"
    "q: device -> East-North-Up quaternion; grav: the reaction to gravity in the\n"
    "device frame (m/s^2; reads +9.81 on z lying flat); lin: linear acceleration\n"
    "in the device frame (m/s^2), the accelerometer less grav; grav and lin are\n"
    "taken in the attitude of the accelerometer's own instant, as the detectors\n"
    "see them (q is carried half a sample ahead); azimuth, pitch, roll: Android getOrientation()\n"
    "angles in degrees (azimuth clockwise from north in [0,360)). A sample the\n"
    "engine refuses (non-finite, implausible, out of order) keeps its row, with\n"
    "the attitude as it stands and empty lin cells.\n"
    "\n"
    "  --6d   ignore the magnetometer (game rotation vector: heading free)\n";

constexpr const char* kHeader = "t,qw,qx,qy,qz,gravx,gravy,gravz,linx,liny,linz,azimuth,pitch,roll\n";

}  // namespace

int cmd_attitude(int argc, char** argv) {
  Args args(argc, argv);
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  const bool six_axis = args.flag("6d");
  const std::vector<std::string> files = args.positional();
  if (!args.error().empty() || files.size() > 1) {
    std::fprintf(stderr, "kinema attitude: %s\n%s",
                 args.error().empty() ? "give at most one FILE" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  log::LabelledLogReader reader;
  if (!reader.open(files.empty() ? "-" : files[0])) {
    std::fprintf(stderr, "kinema attitude: %s\n", reader.error().c_str());
    return kExitBadInput;
  }
  PipelineSettings settings = settings_for(reader, {});
  settings.attitude.use_magnetometer = !six_axis;
  settings.emit_rest_motion = false;
  Pipeline pipeline(settings);

  static char out_buf[1 << 16];
  std::setvbuf(stdout, out_buf, _IOFBF, sizeof out_buf);
  std::fputs(kHeader, stdout);
  ReplayHooks hooks;
  hooks.on_row = [&](const log::LogRow& row, bool imu_pushed) {
    if (!row.has_accel) return;
    // A refused sample still gets its row (the scorers pair rows one to one)
    // with the attitude as it stands, but no linear acceleration: its
    // accelerometer reading was not believed.
    // grav and lin are the engine frame's: in the attitude the accelerometer
    // reading was taken in, as the detectors see them (ImuFrame). The
    // reported q runs half a sample ahead (aligned to optical truth), and
    // gravity taken out with it would leave g |w| dt / 2 of false linear
    // acceleration in a turn (0.4 m/s^2 at 1 rad/s and 12.5 Hz).
    const Quat q = pipeline.attitude();
    const Vec3 grav = pipeline.gravity_device_mps2();
    const AndroidOrientation o = android_orientation(q);
    char lin[96] = ",,";
    if (imu_pushed) {
      const Vec3 l = row.accel_mps2 - grav;
      std::snprintf(lin, sizeof lin, "%.5f,%.5f,%.5f", l.x, l.y, l.z);
    }
    std::fprintf(stdout, "%.*s,%.7f,%.7f,%.7f,%.7f,%.5f,%.5f,%.5f,%s,%.3f,%.3f,%.3f\n",
                 static_cast<int>(row.t_text.size()), row.t_text.data(), q.w, q.x, q.y, q.z,
                 grav.x, grav.y, grav.z, lin, o.azimuth_deg, o.pitch_deg, o.roll_deg);
  };
  replay(reader, pipeline, hooks);
  std::fflush(stdout);
  report_skipped_rows(reader);
  if (!reader.error().empty()) {
    std::fprintf(stderr, "kinema attitude: %s\n", reader.error().c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace kinema::cli

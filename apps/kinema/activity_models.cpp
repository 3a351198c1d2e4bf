#include "apps/kinema/activity_models.hpp"

#include <cstdio>

#include "models/spsw-phone-accel.inc"
#include "models/spsw-phone.inc"

namespace kinema::cli {

const ActivityModel& default_activity_model(bool has_gyro) {
  return has_gyro ? models::spsw_phone::kModel : models::spsw_phone_accel::kModel;
}

bool input_has_gyro(const log::LabelledLogReader& reader, const source::SampleSource* device) {
  return device != nullptr || reader.has_gyro();
}

const ActivityModel* select_activity_model(const std::string& path, bool has_gyro,
                                           std::unique_ptr<training::HostActivityModel>& holder,
                                           std::string& error) {
  if (path.empty()) return &default_activity_model(has_gyro);
  holder = training::load_activity_model(path, error);
  return holder ? &holder->view() : nullptr;
}

bool take_activity_model(const std::string& path, bool has_gyro, const char* command, MotionEngineSettings& settings,
                         std::unique_ptr<training::HostActivityModel>& holder) {
#if KINEMA_WITH_ACTIVITY
  std::string error;
  settings.activity.model = select_activity_model(path, has_gyro, holder, error);
  if (settings.activity.model == nullptr) {
    std::fprintf(stderr, "%s: %s\n", command, error.c_str());
    return false;
  }
#else
  (void)path, (void)has_gyro, (void)command, (void)settings, (void)holder;
#endif
  return true;
}

}  // namespace kinema::cli

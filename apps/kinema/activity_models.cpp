#include "apps/kinema/activity_models.hpp"

#include "models/spsw-phone.inc"

namespace kinema::cli {

const ActivityModel& default_activity_model() { return models::spsw_phone::kModel; }

const ActivityModel* select_activity_model(const std::string& path,
                                           std::unique_ptr<training::HostActivityModel>& holder,
                                           std::string& error) {
  if (path.empty()) return &default_activity_model();
  holder = training::load_activity_model(path, error);
  return holder ? &holder->view() : nullptr;
}

}  // namespace kinema::cli

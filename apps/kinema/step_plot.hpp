// kinema CLI — the pedometer's picture of a run (OpenCV): the step signal,
// detected steps, true steps when the recording has them, cadence over time.
#pragma once
#include <string>
#include <vector>

namespace kinema::cli {

struct StepPlotData {
  std::string title;
  std::vector<double> t_s;             ///< signal sample times
  std::vector<float> signal_mps2;      ///< the detector's filtered step signal
  std::vector<double> detected_t_s;    ///< STEP events' t
  std::vector<double> true_t_s;        ///< event=step rows (may be empty)
  std::vector<double> cadence_t_s;     ///< cadence samples: time ...
  std::vector<float> cadence_spm;      ///< ... and value (0 when not walking)
};

/// Whether OpenCV has an image writer for `png_path`'s extension (checked
/// before a run, which may take as long as the recording); false with *error set.
bool plot_path_usable(const std::string& png_path, std::string* error);

/// Draws the plot into a PNG; false with *error set when it cannot be written.
bool write_step_plot(const StepPlotData& data, const std::string& png_path, std::string* error);

}  // namespace kinema::cli

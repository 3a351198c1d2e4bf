#include "apps/kinema/step_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#if KINEMA_WITH_STEPS
namespace kinema::cli {
namespace {

// Layout, pixels.
constexpr int kWidth = 1600;
constexpr int kMargin = 70;
constexpr int kTitleH = 40;
constexpr int kSignalH = 360;
constexpr int kCadenceH = 200;
constexpr int kGap = 50;
constexpr int kHeight = kTitleH + kSignalH + kGap + kCadenceH + kMargin;
constexpr int kTick = 6;
constexpr double kFont = 0.5;
constexpr int kMaxPoints = 20000;  ///< the signal is thinned to this many points
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrey(200, 200, 200);
const cv::Scalar kSignal(180, 110, 30), kDetected(40, 40, 220), kTrue(40, 160, 40), kCadence(150, 60, 150);

struct Axis {
  double t0, t1;
  int x0, x1;
  int x(double t) const { return x0 + static_cast<int>((t - t0) / (t1 - t0) * (x1 - x0)); }
};

void frame_box(cv::Mat& img, int top, int h, const char* label) {
  cv::rectangle(img, cv::Point(kMargin, top), cv::Point(kWidth - kMargin, top + h), kBlack, 1);
  cv::putText(img, label, cv::Point(kMargin + 5, top + 18), cv::FONT_HERSHEY_SIMPLEX, kFont, kBlack, 1, cv::LINE_AA);
}

void y_labels(cv::Mat& img, int top, int h, double lo, double hi) {
  char tmp[32];
  std::snprintf(tmp, sizeof tmp, "%.1f", hi);
  cv::putText(img, tmp, cv::Point(5, top + 12), cv::FONT_HERSHEY_SIMPLEX, kFont, kBlack, 1, cv::LINE_AA);
  std::snprintf(tmp, sizeof tmp, "%.1f", lo);
  cv::putText(img, tmp, cv::Point(5, top + h), cv::FONT_HERSHEY_SIMPLEX, kFont, kBlack, 1, cv::LINE_AA);
}

}  // namespace

bool write_step_plot(const StepPlotData& d, const std::string& png_path, std::string* error) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, kWhite);
  cv::putText(img, d.title, cv::Point(kMargin, 28), cv::FONT_HERSHEY_SIMPLEX, 0.7, kBlack, 1, cv::LINE_AA);
  const double t0 = d.t_s.empty() ? 0.0 : d.t_s.front();
  const double t1 = d.t_s.empty() ? 1.0 : std::max(d.t_s.back(), t0 + 1e-3);
  const Axis ax{t0, t1, kMargin, kWidth - kMargin};

  // Signal panel.
  const int top = kTitleH;
  float lo = -1.0f, hi = 1.0f;
  for (float v : d.signal_mps2) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const auto y_sig = [&](double v) { return top + kSignalH - static_cast<int>((v - lo) / (hi - lo) * kSignalH); };
  cv::line(img, cv::Point(ax.x0, y_sig(0.0)), cv::Point(ax.x1, y_sig(0.0)), kGrey, 1);
  const size_t stride = std::max<size_t>(1, d.t_s.size() / kMaxPoints);
  std::vector<cv::Point> pts;
  for (size_t i = 0; i < d.t_s.size(); i += stride) pts.emplace_back(ax.x(d.t_s[i]), y_sig(d.signal_mps2[i]));
  if (pts.size() > 1) cv::polylines(img, pts, false, kSignal, 1, cv::LINE_AA);
  for (double t : d.true_t_s) {
    const int x = ax.x(t);
    cv::line(img, cv::Point(x, top + kSignalH - 2 * kTick), cv::Point(x, top + kSignalH), kTrue, 2);
  }
  for (double t : d.detected_t_s) {
    const int x = ax.x(t);
    cv::line(img, cv::Point(x, top), cv::Point(x, top + 2 * kTick), kDetected, 2);
  }
  frame_box(img, top, kSignalH, "step signal (m/s^2); red ticks: detected steps (top), green: true steps (bottom)");
  y_labels(img, top, kSignalH, lo, hi);

  // Cadence panel.
  const int ctop = kTitleH + kSignalH + kGap;
  float cmax = 60.0f;
  for (float c : d.cadence_spm) cmax = std::max(cmax, c);
  cmax = std::ceil(cmax / 20.0f) * 20.0f;
  const auto y_cad = [&](double v) { return ctop + kCadenceH - static_cast<int>(v / cmax * kCadenceH); };
  std::vector<cv::Point> cpts;
  for (size_t i = 0; i < d.cadence_t_s.size(); ++i) cpts.emplace_back(ax.x(d.cadence_t_s[i]), y_cad(d.cadence_spm[i]));
  if (cpts.size() > 1) cv::polylines(img, cpts, false, kCadence, 2, cv::LINE_AA);
  frame_box(img, ctop, kCadenceH, "cadence (steps/min)");
  y_labels(img, ctop, kCadenceH, 0.0, cmax);

  // Time axis.
  const double span = t1 - t0;
  double step = 1.0;
  for (double s : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0}) {
    step = s;
    if (span / s <= 12.0) break;
  }
  for (double t = std::ceil(t0 / step) * step; t <= t1; t += step) {
    const int x = ax.x(t);
    cv::line(img, cv::Point(x, ctop + kCadenceH), cv::Point(x, ctop + kCadenceH + kTick), kBlack, 1);
    char tmp[32];
    std::snprintf(tmp, sizeof tmp, "%.0f s", t);
    cv::putText(img, tmp, cv::Point(x - 15, ctop + kCadenceH + 25), cv::FONT_HERSHEY_SIMPLEX, kFont, kBlack, 1,
                cv::LINE_AA);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(png_path, img);
  } catch (const cv::Exception& e) {
    if (error != nullptr) *error = "cannot write " + png_path + " (" + e.what() + ")";
    return false;
  }
  if (!ok && error != nullptr) *error = "cannot write " + png_path;
  return ok;
}

bool plot_path_usable(const std::string& png_path, std::string* error) {
  bool ok = false;
  try {
    ok = cv::haveImageWriter(png_path);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok && error != nullptr) *error = "--plot " + png_path + ": no image format for that name (give FILE.png)";
  return ok;
}

}  // namespace kinema::cli
#endif  // KINEMA_WITH_STEPS

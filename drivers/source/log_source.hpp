// kinema — a labelled log as a SampleSource: the same rows-to-samples rule as
// the CLI's replay (apps/kinema/replay.cpp): a row with `p` gives a barometer
// sample, a row with accelerometer cells an IMU sample, and a magnetometer
// reading in a row of its own rides on the next IMU sample. Rows the reader
// skips become kMalformedRow issues with their line.
#pragma once
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "drivers/log/labelled_log.hpp"
#include "drivers/source/sample_source.hpp"

namespace kinema::source {

class LogSampleSource final : public SampleSource {
 public:
  LogSampleSource();
  /// Opens `path` ("-" = stdin); false with error() set.
  bool open(const std::string& path);
  /// Same, from memory (tests).
  bool open_memory(std::string data, const std::string& name = "<memory>");

  bool next(SourceItem& item) override;
  void request_stop() override { stop_ = true; }
  std::string name() const override { return reader_.name(); }
  std::string error() const override { return error_.empty() ? reader_.error() : error_; }
  float imu_rate_hz() const override { return rate_hz_; }
  bool has_mag() const override { return reader_.has_mag(); }
  const SourceStats& stats() const override { return stats_; }

  const log::LabelledLogReader& reader() const { return reader_; }
  /// Sees every good row as it is read, before its samples are handed out
  /// (callers that need more than the samples: the truth of an evaluation).
  using RowHook = std::function<void(const log::LogRow& row)>;
  void set_row_hook(RowHook hook) { row_hook_ = std::move(hook); }

 private:
  void after_open();
  log::LabelledLogReader reader_;
  std::deque<SourceItem> pending_;
  SourceStats stats_;
  std::string error_;
  float rate_hz_ = 0.0f;
  int64_t last_t_us_ = 0;
  bool pending_mag_ = false;
  Vec3 pending_mag_ut_;
  RowHook row_hook_;
  volatile bool stop_ = false;
};

}  // namespace kinema::source

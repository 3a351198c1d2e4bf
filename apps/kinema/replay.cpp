#include "apps/kinema/replay.hpp"

#include <cstdio>

namespace kinema::cli {

namespace {

/// Says once on stderr when the log's `# rate_hz:` is far from what its IMU
/// intervals show (source::NominalRateCheck): the engine is told the
/// metadata's rate and relearns the samples' own from the stream (on 100 Hz
/// data marked 10000, after rate_relearn_gaps GAPs), so its first figures
/// are off; not silently.
class WarnOnWrongRate {
 public:
  explicit WarnOnWrongRate(const log::LabelledLogReader& reader) : reader_(reader), check_(reader.nominal_rate_hz()) {}
  void imu_row(int64_t t_us) {
    if (seen_ && check_.add(t_us - last_us_) && check_.wrong()) {
      std::fprintf(stderr, "%s: '# rate_hz: %s' but its samples come at %.1f Hz; the engine relearns their rate\n",
                   reader_.name().c_str(), reader_.meta("rate_hz").c_str(), check_.measured_hz());
    }
    seen_ = true;
    last_us_ = t_us;
  }

 private:
  const log::LabelledLogReader& reader_;
  source::NominalRateCheck check_;
  bool seen_ = false;
  int64_t last_us_ = 0;
};

}  // namespace

PipelineSettings settings_for(const log::LabelledLogReader& reader, PipelineSettings base) {
  if (base.imu_rate_hz <= 0.0f) base.imu_rate_hz = reader.nominal_rate_hz();
  return base;
}

namespace {

/// Hands every queued event to on_event (if any) until the queue is empty.
void drain_events(Pipeline& pipeline, const std::function<void(const Event&)>& on_event) {
  Event events[Pipeline::kQueueCapacity];
  size_t n;
  while ((n = pipeline.poll(events, Pipeline::kQueueCapacity)) > 0) {
    if (!on_event) continue;
    for (size_t i = 0; i < n; ++i) on_event(events[i]);
  }
}

}  // namespace

void replay(log::LabelledLogReader& reader, Pipeline& pipeline, const ReplayHooks& hooks,
            const ReplayOptions& options) {
  const auto drain = [&] { drain_events(pipeline, hooks.on_event); };
  log::LogRow row;
  bool pending_mag = false;
  Vec3 pending_mag_ut;
  WarnOnWrongRate rate_check(reader);
  while (reader.next(row)) {
    if (row.has_pressure) {
      BaroSample b;
      b.t_us = row.t_us;
      b.pressure_hpa = static_cast<float>(row.pressure_hpa);
      pipeline.push_baro(b);
    }
    bool imu_pushed = false;
    if (row.has_accel) {
      rate_check.imu_row(row.t_us);
      ImuSample s;
      s.t_us = row.t_us;
      s.accel_mps2 = row.accel_mps2;
      s.has_gyro = row.has_gyro && !options.drop_gyro;
      if (s.has_gyro) s.gyro_rps = row.gyro_rps;
      if (row.has_mag) {
        s.has_mag = true;
        s.mag_ut = row.mag_ut;
      } else if (pending_mag) {
        s.has_mag = true;
        s.mag_ut = pending_mag_ut;
      }
      pending_mag = false;
      imu_pushed = pipeline.push_imu(s);
    } else if (row.has_mag) {
      pending_mag = true;
      pending_mag_ut = row.mag_ut;
    }
    drain();
    if (hooks.on_row) hooks.on_row(row, imu_pushed);
  }
  pipeline.finish();
  drain();
}

void report_skipped_rows(const log::LabelledLogReader& reader) {
  if (reader.stats().skipped > 0) std::fprintf(stderr, "%s\n", reader.summary().c_str());
}

PipelineSettings settings_for(const source::SampleSource& src, PipelineSettings base) {
  if (base.imu_rate_hz <= 0.0f && src.imu_rate_hz() > 0.0f) base.imu_rate_hz = src.imu_rate_hz();
  return base;
}

void replay_source(source::SampleSource& src, Pipeline& pipeline, const SourceReplayHooks& hooks) {
  const auto drain = [&] { drain_events(pipeline, hooks.on_event); };
  source::SourceItem item;
  while (src.next(item)) {
    if (item.kind == source::SourceItem::Kind::kIssue) {
      if (hooks.on_issue) hooks.on_issue(item.issue);
      continue;
    }
    if (item.kind == source::SourceItem::Kind::kImu) pipeline.push_imu(item.imu);
    if (item.kind == source::SourceItem::Kind::kBaro) pipeline.push_baro(item.baro);
    drain();
    if (hooks.on_sample) hooks.on_sample(item);
    if (hooks.keep_going && !hooks.keep_going(item.t_us())) break;
  }
  pipeline.finish();  // the stream ended: detectors close open episodes
  drain();
}

}  // namespace kinema::cli

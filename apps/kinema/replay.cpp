#include "apps/kinema/replay.hpp"

#include <cstdio>
#include <cstdlib>

namespace kinema::cli {

PipelineSettings settings_for(const log::LabelledLogReader& reader, PipelineSettings base) {
  if (base.imu_rate_hz <= 0.0f) {
    const std::string rate = reader.meta("rate_hz");
    char* end = nullptr;
    const double rate_hz = std::strtod(rate.c_str(), &end);
    if (!rate.empty() && end != nullptr && *end == '\0' && rate_hz > 0.0) {
      base.imu_rate_hz = static_cast<float>(rate_hz);
    }
  }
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

void replay(log::LabelledLogReader& reader, Pipeline& pipeline, const ReplayHooks& hooks) {
  const auto drain = [&] { drain_events(pipeline, hooks.on_event); };
  log::LogRow row;
  bool pending_mag = false;
  Vec3 pending_mag_ut;
  while (reader.next(row)) {
    if (row.has_pressure) {
      BaroSample b;
      b.t_us = row.t_us;
      b.pressure_hpa = static_cast<float>(row.pressure_hpa);
      pipeline.push_baro(b);
    }
    bool imu_pushed = false;
    if (row.has_accel) {
      ImuSample s;
      s.t_us = row.t_us;
      s.accel_mps2 = row.accel_mps2;
      s.has_gyro = row.has_gyro;
      if (row.has_gyro) s.gyro_rps = row.gyro_rps;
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

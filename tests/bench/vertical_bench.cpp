// ns per sample of VerticalMotion (on_imu at 100 Hz with a barometer reading
// every fourth sample, the simulator's lift scenario), and its state size.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "drivers/sim/motion_simulator.hpp"
#include "engine/altitude.hpp"
#include "features/vertical_motion.hpp"

namespace {

using namespace kinema;

struct NullSink final : EventSink {
  size_t n = 0;
  void emit(const Event&) override { ++n; }
};

struct Row {
  ImuSample imu;
  bool baro = false;
  BaroSample b;
};

std::vector<Row> lift_rows() {
  std::vector<Row> out;
  sim::SimSettings settings;
  std::string error;
  sim::simulate("lift", settings, [&](const sim::SimFrame& f) {
    if (f.imu) {
      Row r;
      r.imu.t_us = f.row.t_us;
      r.imu.accel_mps2 = f.row.accel_mps2;
      out.push_back(r);
    }
    if (f.baro && !out.empty()) {
      out.back().baro = true;
      out.back().b = BaroSample{f.row.t_us, static_cast<float>(f.row.pressure_hpa)};
    }
  }, &error);
  return out;
}

void BM_VerticalMotion(benchmark::State& state) {
  static const std::vector<Row> rows = lift_rows();
  VerticalMotion d;
  NullSink sink;
  ImuFrame f;
  f.dt_s = 0.01f;
  f.fused = true;
  size_t i = 0;
  for (auto _ : state) {
    const Row& r = rows[i];
    f.sample = &r.imu;
    d.on_imu(f, sink);
    if (r.baro) d.on_baro(r.b, pressure_altitude_m(r.b.pressure_hpa), sink);
    if (++i == rows.size()) {
      i = 0;
      d.reset();  // the rows' times start again
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["state_bytes"] = static_cast<double>(sizeof(VerticalMotion));
  benchmark::DoNotOptimize(sink.n);
}
BENCHMARK(BM_VerticalMotion);

}  // namespace

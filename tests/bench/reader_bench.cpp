// Throughput of LabelledLogReader on a large BROAD-like log, plain and gzip.
// The files are generated once per process in the temp directory and removed
// at exit; bytes/s counts the file bytes (compressed bytes for gzip).
#include <benchmark/benchmark.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "drivers/log/labelled_log.hpp"

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kPlainTargetBytes = 50u * 1024 * 1024;
constexpr double kRowPeriodS = 0.0035;  // BROAD runs at 285.7 Hz
constexpr int kPhaseSteps = 1000;       // values cycle so that text lengths vary

struct BenchFiles {
  fs::path plain, gzip;
  std::uintmax_t plain_bytes = 0, gzip_bytes = 0;

  BenchFiles() {
    const fs::path dir = fs::temp_directory_path();
    const std::string stem = "kinema_reader_bench_" + std::to_string(::getpid());
    plain = dir / (stem + ".csv");
    gzip = dir / (stem + ".csv.gz");
    std::FILE* out = std::fopen(plain.string().c_str(), "wb");
    gzFile gz = gzopen(gzip.string().c_str(), "wb");
    if (out == nullptr || gz == nullptr) return;
    const std::string head =
        "# format: kinema-log 1\n# dataset: bench\n"
        "t,ax,ay,az,gx,gy,gz,mx,my,mz,true_qw,true_qx,true_qy,true_qz,true_moving\n";
    std::fputs(head.c_str(), out);
    gzputs(gz, head.c_str());
    char line[256];
    std::size_t written = head.size();
    for (long i = 0; written < kPlainTargetBytes; ++i) {
      const double phase = static_cast<double>(i % kPhaseSteps) / kPhaseSteps;
      const int n = std::snprintf(line, sizeof line,
                                  "%.6f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,%.6f,%.6f,%.6f,%.6f,%d\n",
                                  static_cast<double>(i) * kRowPeriodS, phase - 0.5, -0.3 * phase, 9.81 - phase,
                                  0.001 * phase, -0.004, 0.005 + phase, 0.2 + phase, 15.8, -38.3 * phase,
                                  0.9997, -0.0195 * phase, 0.0122, -0.0079, static_cast<int>(i % 2));
      std::fwrite(line, 1, static_cast<std::size_t>(n), out);
      gzwrite(gz, line, static_cast<unsigned>(n));
      written += static_cast<std::size_t>(n);
    }
    std::fclose(out);
    gzclose(gz);
    plain_bytes = fs::file_size(plain);
    gzip_bytes = fs::file_size(gzip);
  }
  ~BenchFiles() {
    std::error_code ec;
    fs::remove(plain, ec);
    fs::remove(gzip, ec);
  }
};

const BenchFiles& files() {
  static const BenchFiles f;
  return f;
}

/// `bytes` is the file size (bytes/s); `csv_bytes` the decoded size, reported
/// as a rate too so that gzip and plain compare on the same text.
void read_file(benchmark::State& state, const fs::path& path, std::uintmax_t bytes, std::uintmax_t csv_bytes) {
  if (bytes == 0) {
    state.SkipWithError("could not generate the benchmark file");
    return;
  }
  uint64_t rows = 0;
  for (auto _ : state) {
    kinema::log::LabelledLogReader reader;
    if (!reader.open(path.string())) {
      state.SkipWithError(reader.error().c_str());
      return;
    }
    kinema::log::LogRow row;
    double checksum = 0.0;
    while (reader.next(row)) checksum += row.accel_mps2.z;
    benchmark::DoNotOptimize(checksum);
    rows = reader.stats().rows;
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["csv_bytes_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(csv_bytes),
                         benchmark::Counter::kIsRate, benchmark::Counter::kIs1024);
}

void BM_ReadPlainCsv(benchmark::State& state) { read_file(state, files().plain, files().plain_bytes, files().plain_bytes); }
void BM_ReadGzipCsv(benchmark::State& state) { read_file(state, files().gzip, files().gzip_bytes, files().plain_bytes); }

BENCHMARK(BM_ReadPlainCsv)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadGzipCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

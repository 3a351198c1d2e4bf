// kinema — reader and writer for the labelled-log format (kinema-log 1) of
// ../shared/data/README.md: '# key: value' metadata lines, a header naming
// the columns (any order, unknown ones ignored), then one row per instant with
// empty cells for "no value". Plain .csv and gzip .csv.gz alike, file or stdin.
//
// Host side (drivers/): may use the standard library freely; no exception
// leaves this interface.
#pragma once
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/quaternion.hpp"
#include "engine/vec3.hpp"

namespace kinema::log {

/// One row of a labelled log. The string_views point into the reader's
/// buffer and stay valid only until the next call to next().
struct LogRow {
  uint64_t line = 0;         ///< 1-based line number in the file
  double t_s = 0.0;          ///< `t`, seconds, recording time base
  int64_t t_us = 0;          ///< llround(t_s * 1e6)
  std::string_view t_text;   ///< the `t` cell exactly as written
  bool has_accel = false, has_gyro = false, has_mag = false;
  bool has_pressure = false, has_truth = false;
  Vec3 accel_mps2, gyro_rps, mag_ut;
  double pressure_hpa = 0.0;
  Quat true_q;               ///< device -> ENU, as written (not renormalised)
  int true_moving = -1;      ///< 0/1, or -1 when the column or cell is empty
  std::string_view label;    ///< empty when unlabelled or absent
  std::string_view event;    ///< empty when no event at this row
};

/// Counts kept while reading.
struct ReaderStats {
  uint64_t rows = 0;     ///< rows returned by next()
  uint64_t skipped = 0;  ///< malformed rows skipped (each reported)
};

class LabelledLogReader {
 public:
  /// Receives one human-readable message per problem, already prefixed with
  /// "FILE:LINE: ". The default sink writes the first 20 to stderr and then
  /// only counts.
  using DiagnosticSink = std::function<void(const std::string&)>;

  LabelledLogReader();
  ~LabelledLogReader();
  LabelledLogReader(const LabelledLogReader&) = delete;
  LabelledLogReader& operator=(const LabelledLogReader&) = delete;

  /// Opens `path` ("-" = stdin). Gzip is recognised by its magic bytes, not the
  /// name. Reads metadata and the header. False with error() set when the file
  /// cannot be opened, is empty, or has no `t` column.
  bool open(const std::string& path);
  /// Same, from a string in memory (tests, fuzzing); `name` is used in messages.
  bool open_memory(std::string data, const std::string& name = "<memory>");

  /// The next good row; false at end of input (or after a fatal read error,
  /// then error() is set). Malformed rows are reported, counted, skipped:
  /// wrong cell count, unparsable number, NaN/Inf, an incomplete column group,
  /// `t` not after the previous row's `t` (backwards or repeating).
  bool next(LogRow& row);

  const std::vector<std::pair<std::string, std::string>>& metadata() const;
  /// Value of a metadata key, or `fallback` when absent.
  std::string meta(const std::string& key, const std::string& fallback = "") const;
  /// The `# rate_hz:` metadata as a rate, Hz; 0 when absent or no rate (not a
  /// whole number, <= 0, or beyond a float: 1e300 would reach the engine as
  /// an infinite float).
  float nominal_rate_hz() const;
  const std::vector<std::string>& columns() const;
  bool has_column(const std::string& name) const;
  bool has_truth() const;   ///< all of true_qw..true_qz present
  bool has_gyro() const;
  bool has_mag() const;

  const ReaderStats& stats() const;
  const std::string& error() const;  ///< empty when fine
  const std::string& name() const;   ///< path as given, for messages
  void set_diagnostic_sink(DiagnosticSink sink);
  /// One line for stderr: "NAME: N rows read, M skipped (first at line L: reason)".
  std::string summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes a labelled log: plain, or gzip when the path ends in ".gz"; "-" is
/// stdout. Columns are fixed at construction by the flags below.
struct LogColumns {
  bool accel = true, gyro = true, mag = false, pressure = false;
  bool truth = false, moving = false, label = false, event = false;
};

class LabelledLogWriter {
 public:
  LabelledLogWriter();
  ~LabelledLogWriter();
  LabelledLogWriter(const LabelledLogWriter&) = delete;
  LabelledLogWriter& operator=(const LabelledLogWriter&) = delete;

  /// Opens the output and writes `# format: kinema-log 1`, the other metadata
  /// in order, and the header. False with error() set on failure.
  bool open(const std::string& path, const LogColumns& cols,
            const std::vector<std::pair<std::string, std::string>>& metadata);
  /// Writes one row; groups whose has_* flag is false are left empty. `t` is
  /// written with 6 decimals from t_s; label/event only when their column is on.
  bool write(const LogRow& row);
  bool close();
  const std::string& error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinema::log

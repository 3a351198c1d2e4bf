// kinema — writer for labelled logs (kinema-log 1), plain or gzip.
//
// Everything it writes must read back with LabelledLogReader, so a row the
// reader would reject (non-finite number, a text cell with a comma or a line
// break) is refused here instead of being written.
#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/log/labelled_log.hpp"
#include "drivers/log/log_format.hpp"

namespace kinema::log {

namespace {

namespace fmt = kinema::log::format;

constexpr std::string_view kGzipSuffix = ".gz";
constexpr char kTimeFormat[] = "%.6f";
/// Sensor vectors are floats: 6 significant digits keep their resolution
/// without printing float noise.
constexpr char kSensorFormat[] = "%.6g";
constexpr char kPressureFormat[] = "%.4f";
constexpr char kQuaternionFormat[] = "%.6f";
/// Large enough for "%.6f" of any double (up to 1e308 plus sign and decimals).
constexpr std::size_t kNumberChars = 320;
constexpr unsigned kGzipBufferBytes = 256 * 1024;

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool has_line_break(std::string_view s) { return s.find_first_of("\r\n") != std::string_view::npos; }

/// Which group a field belongs to, or -1 (t, true_moving, label, event).
int group_of(int field) {
  for (std::size_t g = 0; g < fmt::kGroupCount; ++g) {
    const fmt::Group& group = fmt::kGroups[g];
    if (field >= group.first && field < group.first + group.size) return static_cast<int>(g);
  }
  return -1;
}

bool column_enabled(const LogColumns& cols, int field) {
  switch (group_of(field)) {
    case fmt::kAccel: return cols.accel;
    case fmt::kGyro: return cols.gyro;
    case fmt::kMag: return cols.mag;
    case fmt::kPressure: return cols.pressure;
    case fmt::kTruth: return cols.truth;
    default: break;
  }
  switch (field) {
    case fmt::kT: return true;
    case fmt::kMoving: return cols.moving;
    case fmt::kLabel: return cols.label;
    case fmt::kEvent: return cols.event;
    default: return false;
  }
}

bool row_has_group(const LogRow& row, int group) {
  switch (group) {
    case fmt::kAccel: return row.has_accel;
    case fmt::kGyro: return row.has_gyro;
    case fmt::kMag: return row.has_mag;
    case fmt::kPressure: return row.has_pressure;
    case fmt::kTruth: return row.has_truth;
    default: return false;
  }
}

/// The numeric value of a group field of `row`, and the printf format for it.
double group_value(const LogRow& row, int field, const char*& format) {
  format = kSensorFormat;
  switch (field) {
    case fmt::kAx: return row.accel_mps2.x;
    case fmt::kAy: return row.accel_mps2.y;
    case fmt::kAz: return row.accel_mps2.z;
    case fmt::kGx: return row.gyro_rps.x;
    case fmt::kGy: return row.gyro_rps.y;
    case fmt::kGz: return row.gyro_rps.z;
    case fmt::kMx: return row.mag_ut.x;
    case fmt::kMy: return row.mag_ut.y;
    case fmt::kMz: return row.mag_ut.z;
    default: break;
  }
  format = field == fmt::kP ? kPressureFormat : kQuaternionFormat;
  switch (field) {
    case fmt::kP: return row.pressure_hpa;
    case fmt::kQw: return row.true_q.w;
    case fmt::kQx: return row.true_q.x;
    case fmt::kQy: return row.true_q.y;
    case fmt::kQz: return row.true_q.z;
    default: return 0.0;
  }
}

}  // namespace

struct LabelledLogWriter::Impl {
  std::FILE* file = nullptr;
  bool owns_file = false;
  gzFile gz = nullptr;
  std::vector<int> fields;  ///< enabled Fields, canonical order
  std::string line;         ///< reused for every row: no allocation per row
  std::string error;

  bool is_open() const { return file != nullptr || gz != nullptr; }

  bool emit(const std::string& text) {
    if (gz != nullptr) {
      if (text.empty()) return true;
      if (gzwrite(gz, text.data(), static_cast<unsigned>(text.size())) == 0) {
        int code = 0;
        const char* msg = gzerror(gz, &code);
        error = std::string("gzip write failed (") + (msg != nullptr ? msg : "?") + ")";
        return false;
      }
      return true;
    }
    if (std::fwrite(text.data(), 1, text.size(), file) != text.size()) {
      error = std::string("write failed (") + std::strerror(errno) + ")";
      return false;
    }
    return true;
  }

  bool append_number(double value, const char* format, const char* what) {
    if (!std::isfinite(value)) {
      error = std::string("row not written: ") + what + " is not finite";
      return false;
    }
    char text[kNumberChars];
    const int n = std::snprintf(text, sizeof text, format, value);
    if (n < 0 || static_cast<std::size_t>(n) >= sizeof text) {
      error = std::string("row not written: cannot format ") + what;
      return false;
    }
    line.append(text, static_cast<std::size_t>(n));
    return true;
  }

  bool append_text(std::string_view text, const char* what) {
    if (text.find(',') != std::string_view::npos || has_line_break(text)) {
      error = std::string("row not written: ") + what + " contains a comma or a line break";
      return false;
    }
    line.append(text.data(), text.size());
    return true;
  }

  bool append_cell(const LogRow& row, int field) {
    const char* what = fmt::kFieldNames[static_cast<std::size_t>(field)].data();
    switch (field) {
      case fmt::kT: return append_number(row.t_s, kTimeFormat, what);
      case fmt::kMoving:
        if (row.true_moving >= 0) line += row.true_moving > 0 ? '1' : '0';
        return true;
      case fmt::kLabel: return append_text(row.label, what);
      case fmt::kEvent: return append_text(row.event, what);
      default: break;
    }
    if (!row_has_group(row, group_of(field))) return true;
    const char* format = nullptr;
    const double value = group_value(row, field, format);
    return append_number(value, format, what);
  }

  bool open_output(const std::string& path) {
    if (path == "-") {
      file = stdout;
      return true;
    }
    if (ends_with(path, kGzipSuffix)) {
      gz = gzopen(path.c_str(), "wb");
      if (gz == nullptr) {
        error = path + ": cannot open for writing (" + std::strerror(errno) + ")";
        return false;
      }
      gzbuffer(gz, kGzipBufferBytes);
      return true;
    }
    file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) {
      error = path + ": cannot open for writing (" + std::strerror(errno) + ")";
      return false;
    }
    owns_file = true;
    return true;
  }

  bool close() {
    bool ok = true;
    if (gz != nullptr) {
      const int rc = gzclose(gz);
      if (rc != Z_OK && error.empty()) error = "gzip close failed (zlib error " + std::to_string(rc) + ")";
      ok = rc == Z_OK;
    } else if (file != nullptr) {
      ok = std::fflush(file) == 0 && !std::ferror(file);
      if (owns_file && std::fclose(file) != 0) ok = false;
      if (!ok && error.empty()) error = std::string("close failed (") + std::strerror(errno) + ")";
    }
    gz = nullptr;
    file = nullptr;
    owns_file = false;
    return ok;
  }
};

LabelledLogWriter::LabelledLogWriter() : impl_(std::make_unique<Impl>()) {}
LabelledLogWriter::~LabelledLogWriter() { impl_->close(); }

bool LabelledLogWriter::open(const std::string& path, const LogColumns& cols,
                             const std::vector<std::pair<std::string, std::string>>& metadata) {
  try {
    Impl& d = *impl_;
    d.close();
    d.error.clear();
    std::string head = "# " + std::string(fmt::kFormatKey) + ": " + std::string(fmt::kFormatValue) + "\n";
    for (const auto& [key, value] : metadata) {
      // Passing a reader's metadata() straight through must not repeat the format line.
      if (key == fmt::kFormatKey) continue;
      if (key.empty() || key.find(':') != std::string::npos || has_line_break(key) || has_line_break(value)) {
        d.error = path + ": bad metadata key or value (" + key + ")";
        return false;
      }
      head += "# " + key + ": " + value + "\n";
    }
    d.fields.clear();
    for (int f = 0; f < fmt::kFieldCount; ++f) {
      if (!column_enabled(cols, f)) continue;
      if (!d.fields.empty()) head += ',';
      head += fmt::kFieldNames[static_cast<std::size_t>(f)];
      d.fields.push_back(f);
    }
    head += '\n';
    if (!d.open_output(path)) return false;
    if (!d.emit(head)) {
      d.close();
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    impl_->error = path + ": " + e.what();
  } catch (...) {
    impl_->error = path + ": unknown failure";
  }
  impl_->close();
  return false;
}

bool LabelledLogWriter::write(const LogRow& row) {
  try {
    Impl& d = *impl_;
    if (!d.is_open()) {
      d.error = "write on a writer that is not open";
      return false;
    }
    d.line.clear();
    for (std::size_t i = 0; i < d.fields.size(); ++i) {
      if (i > 0) d.line += ',';
      if (!d.append_cell(row, d.fields[i])) return false;
    }
    d.line += '\n';
    return d.emit(d.line);
  } catch (const std::exception& e) {
    impl_->error = e.what();
  } catch (...) {
    impl_->error = "unknown failure";
  }
  return false;
}

bool LabelledLogWriter::close() {
  try {
    return impl_->close();
  } catch (...) {
    return false;
  }
}

const std::string& LabelledLogWriter::error() const { return impl_->error; }

}  // namespace kinema::log

// kinema — streaming reader for labelled logs (kinema-log 1).
//
// Memory stays constant whatever the file size: one line buffer of
// kLineBufferBytes (which is also the longest line accepted) plus, for gzip,
// one compressed-input chunk (log_input.hpp). Rows are split by hand and numbers parsed with
// std::from_chars because a general CSV library or iostreams would cost an
// order of magnitude in throughput on multi-hundred-MB recordings.
#include <array>
#include <charconv>
#include <cstdlib>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "drivers/log/labelled_log.hpp"
#include "drivers/log/log_format.hpp"
#include "drivers/log/log_input.hpp"

namespace kinema::log {

namespace {

namespace fmt = kinema::log::format;
using input::ByteBuffer;
using input::Decoder;

constexpr std::size_t kLineBufferBytes = 256 * 1024;
constexpr uint64_t kDefaultSinkShown = 20;
/// Cell text quoted in a message is cut here: a fuzzed megabyte cell must not
/// become a megabyte of stderr.
constexpr std::size_t kQuotedCellChars = 40;
constexpr double kMicrosPerSecond = 1e6;
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
/// |t| beyond this would overflow int64 microseconds in t_us.
constexpr double kMaxAbsTimeS = 9.0e12;

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// A cell for a message: quoted, cut, non-printables replaced.
std::string quoted(std::string_view cell) {
  std::string out = "\"";
  const std::size_t n = cell.size() < kQuotedCellChars ? cell.size() : kQuotedCellChars;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(cell[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (cell.size() > n) out += "...";
  out += '"';
  return out;
}

enum class NumberStatus { kOk, kUnparsable, kNotFinite, kOutOfRange };

NumberStatus parse_number(std::string_view cell, double& value) {
  cell = trim(cell);
  // from_chars rejects a leading '+', which some exporters write.
  if (cell.size() > 1 && cell.front() == '+' && cell[1] != '-' && cell[1] != '+') {
    cell.remove_prefix(1);
  }
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return NumberStatus::kUnparsable;
  if (!std::isfinite(value)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

const char* number_problem(NumberStatus status) {
  switch (status) {
    case NumberStatus::kUnparsable: return "unparsable number";
    case NumberStatus::kNotFinite: return "not a finite number";
    case NumberStatus::kOutOfRange: return "number out of range";
    case NumberStatus::kOk: break;
  }
  return "number ok";
}

/// One line from the decoded stream, without its '\n' and a trailing '\r'.
struct Line {
  std::string_view text;
  uint64_t number = 0;
  bool too_long = false;  ///< longer than the buffer; text is empty
};

}  // namespace

struct LabelledLogReader::Impl {
  Impl() : buffer(kLineBufferBytes) { reset(""); }

  // --- input ---------------------------------------------------------------
  Decoder decoder;
  ByteBuffer buffer;
  std::size_t begin = 0, end = 0;
  bool input_done = false;
  bool skipping_long_line = false;
  uint64_t line_number = 0;

  // --- header ----------------------------------------------------------------
  std::string name;
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<std::string> columns;
  std::vector<int> field_of_column;  ///< Field per column, -1 = ignored
  std::array<bool, fmt::kGroupCount> group_present{};
  bool has_moving = false;

  // --- row state -------------------------------------------------------------
  bool opened = false;
  bool have_previous = false;
  int64_t previous_t_us = 0;
  std::string previous_t_text;
  ReaderStats stats;
  uint64_t first_skip_line = 0;
  std::string first_skip_reason;
  std::string error;
  DiagnosticSink sink;
  uint64_t default_sink_messages = 0;

  void reset(const std::string& new_name) {
    begin = end = 0;
    input_done = false;
    skipping_long_line = false;
    line_number = 0;
    name = new_name;
    metadata.clear();
    columns.clear();
    field_of_column.clear();
    group_present.fill(false);
    has_moving = false;
    opened = false;
    have_previous = false;
    previous_t_us = 0;
    previous_t_text.clear();
    stats = ReaderStats{};
    first_skip_line = 0;
    first_skip_reason.clear();
    error.clear();
    default_sink_messages = 0;
  }

  void install_default_sink() {
    sink = [this](const std::string& message) {
      if (default_sink_messages++ < kDefaultSinkShown) std::fprintf(stderr, "%s\n", message.c_str());
    };
  }

  std::string where(uint64_t line) const { return name + ":" + std::to_string(line) + ": "; }

  void report(uint64_t line, const std::string& reason, const std::string& detail) {
    if (!sink) return;
    std::string message = where(line) + reason;
    if (!detail.empty()) message += " (" + detail + ")";
    try {
      sink(message);
    } catch (...) {
      // A throwing sink must not take the reader down with it.
    }
  }

  /// Reports a malformed row and counts it; always false so that row parsers
  /// can `return skip(...)`.
  bool skip(uint64_t line, const std::string& reason, const std::string& detail) {
    if (stats.skipped++ == 0) {
      first_skip_line = line;
      first_skip_reason = reason;
    }
    report(line, reason, detail);
    return false;
  }

  bool start(const std::string& new_name) {
    reset(new_name);
    std::string why;
    if (!decoder.start(why)) {
      error = name + ": " + why;
      return false;
    }
    return read_header();
  }

  bool next_line(Line& line) {
    for (;;) {
      char* const data = buffer.data();
      const std::size_t available = end - begin;
      const auto* newline = static_cast<const char*>(std::memchr(data + begin, '\n', available));
      if (newline != nullptr || (input_done && available > 0 && error.empty())) {
        const std::size_t length = newline != nullptr ? static_cast<std::size_t>(newline - (data + begin)) : available;
        std::string_view text(data + begin, length);
        begin += newline != nullptr ? length + 1 : length;
        ++line_number;
        if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
        // A UTF-8 byte-order mark (spreadsheet exports on Windows write one)
        // marks the encoding; it is not part of the first line.
        if (line_number == 1 && text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
        line.number = line_number;
        line.too_long = skipping_long_line;
        line.text = skipping_long_line ? std::string_view() : text;
        skipping_long_line = false;
        return true;
      }
      if (input_done) return false;
      if (begin > 0) {
        std::memmove(data, data + begin, available);
        end = available;
        begin = 0;
      }
      if (end == buffer.size()) {
        // Constant memory over growing the buffer: the rest of an over-long
        // line is dropped and the line reported once its end is found.
        skipping_long_line = true;
        end = 0;
      }
      std::string why;
      const std::size_t got = decoder.read(data + end, buffer.size() - end, why);
      end += got;
      if (got == 0) {
        input_done = true;
        if (!why.empty()) error = where(line_number + 1) + why;
        if (skipping_long_line && error.empty()) {
          // An over-long final line without newline still counts as a line.
          begin = end = 0;
          ++line_number;
          line = Line{{}, line_number, true};
          skipping_long_line = false;
          return true;
        }
      }
    }
  }

  static bool is_blank_line(std::string_view text) { return trim(text).empty(); }

  void add_metadata(std::string_view text) {
    text.remove_prefix(1);  // '#'
    const std::size_t colon = text.find(':');
    if (colon == std::string_view::npos) return;  // a free comment, not metadata
    const std::string_view key = trim(text.substr(0, colon));
    if (key.empty()) return;
    metadata.emplace_back(std::string(key), std::string(trim(text.substr(colon + 1))));
  }

  bool read_header() {
    Line line;
    bool saw_metadata = false;
    while (next_line(line)) {
      if (line.too_long) {
        error = where(line.number) + "line longer than " + std::to_string(kLineBufferBytes) +
                " bytes before the header";
        return false;
      }
      if (is_blank_line(line.text)) continue;
      if (line.text.front() == '#') {
        saw_metadata = true;
        add_metadata(line.text);
        continue;
      }
      return parse_header(line);
    }
    if (!error.empty()) return false;
    error = name + (saw_metadata ? ": no header line after the metadata" : ": empty input, no header");
    return false;
  }

  bool parse_header(const Line& line) {
    std::string_view rest = line.text;
    for (;;) {
      const std::size_t comma = rest.find(',');
      columns.emplace_back(trim(rest.substr(0, comma)));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    std::array<int, fmt::kFieldCount> column_of_field;
    column_of_field.fill(-1);
    field_of_column.assign(columns.size(), -1);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const int field = fmt::field_of(columns[c]);
      if (field < 0) continue;
      if (column_of_field[static_cast<std::size_t>(field)] >= 0) {
        error = where(line.number) + "duplicate column (" + quoted(columns[c]) + ")";
        return false;
      }
      column_of_field[static_cast<std::size_t>(field)] = static_cast<int>(c);
      field_of_column[c] = field;
    }
    if (column_of_field[fmt::kT] < 0) {
      error = where(line.number) + "no `t` column in the header (" + quoted(line.text) + ")";
      return false;
    }
    for (std::size_t g = 0; g < fmt::kGroupCount; ++g) {
      const fmt::Group& group = fmt::kGroups[g];
      int present = 0;
      for (int f = group.first; f < group.first + group.size; ++f) {
        present += column_of_field[static_cast<std::size_t>(f)] >= 0 ? 1 : 0;
      }
      group_present[g] = present == group.size;
      if (present == 0 || present == group.size) continue;
      // A group that can never be complete is dropped rather than failing
      // every row: the other columns are still worth reading.
      for (int f = group.first; f < group.first + group.size; ++f) {
        const int c = column_of_field[static_cast<std::size_t>(f)];
        if (c >= 0) field_of_column[static_cast<std::size_t>(c)] = -1;
      }
      report(line.number, "incomplete column group in the header, ignored",
             std::string(group.name) + ": " + std::to_string(present) + " of " +
                 std::to_string(group.size) + " columns");
    }
    has_moving = column_of_field[fmt::kMoving] >= 0;
    opened = true;
    return true;
  }

  using Cells = std::array<std::string_view, fmt::kFieldCount>;

  /// Number in `cells[field]`; false (reported, counted) when it is no finite number.
  bool number_cell(const Line& line, const Cells& cells, int field, double& value) {
    const std::string_view cell = cells[static_cast<std::size_t>(field)];
    const NumberStatus status = parse_number(cell, value);
    if (status == NumberStatus::kOk) return true;
    return skip(line.number, number_problem(status),
                std::string(fmt::kFieldNames[static_cast<std::size_t>(field)]) + ": " + quoted(cell));
  }

  /// Float sensor value: also rejects finite doubles a float cannot hold.
  bool float_cell(const Line& line, const Cells& cells, int field, float& value) {
    double v = 0.0;
    if (!number_cell(line, cells, field, v)) return false;
    if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
      return skip(line.number, number_problem(NumberStatus::kOutOfRange),
                  std::string(fmt::kFieldNames[static_cast<std::size_t>(field)]) + ": " +
                      quoted(cells[static_cast<std::size_t>(field)]));
    }
    value = static_cast<float>(v);
    return true;
  }

  /// How many of the group's cells hold something; 0 or all, else reported.
  bool group_filled(const Line& line, const Cells& cells, int g, bool& filled) {
    const fmt::Group& group = fmt::kGroups[static_cast<std::size_t>(g)];
    filled = false;
    if (!group_present[static_cast<std::size_t>(g)]) return true;
    int given = 0;
    for (int f = group.first; f < group.first + group.size; ++f) {
      given += cells[static_cast<std::size_t>(f)].empty() ? 0 : 1;
    }
    if (given != 0 && given != group.size) {
      return skip(line.number, "incomplete column group",
                  std::string(group.name) + ": " + std::to_string(given) + " of " +
                      std::to_string(group.size) + " cells");
    }
    filled = given == group.size;
    return true;
  }

  /// A group of float cells: fills `targets` (one per field of the group).
  template <std::size_t N>
  bool float_group(const Line& line, const Cells& cells, int g, bool& has,
                   const std::array<float*, N>& targets) {
    if (!group_filled(line, cells, g, has)) return false;
    if (!has) return true;
    const int first = fmt::kGroups[static_cast<std::size_t>(g)].first;
    for (std::size_t i = 0; i < N; ++i) {
      if (!float_cell(line, cells, first + static_cast<int>(i), *targets[i])) return false;
    }
    return true;
  }

  bool vec3_group(const Line& line, const Cells& cells, int g, bool& has, Vec3& v) {
    return float_group<3>(line, cells, g, has, {&v.x, &v.y, &v.z});
  }

  bool split(const Line& line, Cells& cells) {
    cells.fill(std::string_view());
    const char* p = line.text.data();
    const char* const stop = p + line.text.size();
    const std::size_t column_count = field_of_column.size();
    std::size_t column = 0;
    for (;;) {
      const char* q = p;
      while (q != stop && *q != ',') ++q;
      if (column < column_count) {
        const int field = field_of_column[column];
        if (field >= 0) cells[static_cast<std::size_t>(field)] = std::string_view(p, static_cast<std::size_t>(q - p));
      }
      ++column;
      if (q == stop) break;
      p = q + 1;
    }
    if (column == column_count) return true;
    return skip(line.number, column < column_count ? "too few cells" : "too many cells",
                std::to_string(column) + " cells, header has " + std::to_string(column_count));
  }

  bool time_cell(const Line& line, const Cells& cells, LogRow& row) {
    const std::string_view text = cells[fmt::kT];
    if (trim(text).empty()) return skip(line.number, "missing t", "empty cell");
    double t_s = 0.0;
    if (!number_cell(line, cells, fmt::kT, t_s)) return false;
    if (std::fabs(t_s) > kMaxAbsTimeS) return skip(line.number, "time out of range", "t: " + quoted(text));
    const int64_t t_us = std::llround(t_s * kMicrosPerSecond);
    // Compared in whole microseconds, the resolution consumers use (t_us).
    if (have_previous && t_us <= previous_t_us) {
      return skip(line.number, t_us == previous_t_us ? "time repeats" : "time goes backwards",
                  "t " + quoted(text) + " after " + quoted(previous_t_text));
    }
    row.t_s = t_s;
    row.t_us = t_us;
    row.t_text = text;
    return true;
  }

  bool moving_cell(const Line& line, const Cells& cells, int& moving) {
    moving = -1;
    if (!has_moving || trim(cells[fmt::kMoving]).empty()) return true;
    double v = 0.0;
    if (!number_cell(line, cells, fmt::kMoving, v)) return false;
    if (v != 0.0 && v != 1.0) return skip(line.number, "true_moving is not 0 or 1", quoted(cells[fmt::kMoving]));
    moving = v == 1.0 ? 1 : 0;
    return true;
  }

  bool parse_row(const Line& line, LogRow& out) {
    Cells cells;
    if (!split(line, cells)) return false;
    LogRow row;
    row.line = line.number;
    if (!time_cell(line, cells, row)) return false;
    if (!vec3_group(line, cells, fmt::kAccel, row.has_accel, row.accel_mps2) ||
        !vec3_group(line, cells, fmt::kGyro, row.has_gyro, row.gyro_rps) ||
        !vec3_group(line, cells, fmt::kMag, row.has_mag, row.mag_ut)) {
      return false;
    }
    if (!group_filled(line, cells, fmt::kPressure, row.has_pressure)) return false;
    if (row.has_pressure) {
      if (!number_cell(line, cells, fmt::kP, row.pressure_hpa)) return false;
    }
    Quat& q = row.true_q;
    if (!float_group<4>(line, cells, fmt::kTruth, row.has_truth, {&q.w, &q.x, &q.y, &q.z})) return false;
    if (!moving_cell(line, cells, row.true_moving)) return false;
    row.label = trim(cells[fmt::kLabel]);
    row.event = trim(cells[fmt::kEvent]);
    have_previous = true;
    previous_t_us = row.t_us;
    previous_t_text.assign(row.t_text.data(), row.t_text.size());
    out = row;
    return true;
  }

  bool next(LogRow& row) {
    if (!opened) return false;
    Line line;
    while (next_line(line)) {
      if (line.too_long) {
        skip(line.number, "line too long", "more than " + std::to_string(kLineBufferBytes) + " bytes");
        continue;
      }
      if (is_blank_line(line.text) || line.text.front() == '#') continue;
      if (parse_row(line, row)) {
        ++stats.rows;
        return true;
      }
    }
    return false;
  }
};

LabelledLogReader::LabelledLogReader() : impl_(std::make_unique<Impl>()) { impl_->install_default_sink(); }
LabelledLogReader::~LabelledLogReader() = default;

bool LabelledLogReader::open(const std::string& path) {
  try {
    impl_->reset(path);
    std::string why;
    if (!impl_->decoder.raw().open_file(path, why)) {
      impl_->error = path + ": cannot open (" + why + ")";
      return false;
    }
    return impl_->start(path);
  } catch (const std::exception& e) {
    impl_->error = path + ": " + e.what();
  } catch (...) {
    impl_->error = path + ": unknown failure";
  }
  impl_->opened = false;
  return false;
}

bool LabelledLogReader::open_memory(std::string data, const std::string& name) {
  try {
    impl_->decoder.raw().open_memory(std::move(data));
    return impl_->start(name);
  } catch (const std::exception& e) {
    impl_->error = name + ": " + e.what();
  } catch (...) {
    impl_->error = name + ": unknown failure";
  }
  impl_->opened = false;
  return false;
}

bool LabelledLogReader::next(LogRow& row) {
  try {
    return impl_->next(row);
  } catch (const std::exception& e) {
    impl_->error = impl_->name + ": " + e.what();
  } catch (...) {
    impl_->error = impl_->name + ": unknown failure";
  }
  impl_->opened = false;
  return false;
}

const std::vector<std::pair<std::string, std::string>>& LabelledLogReader::metadata() const {
  return impl_->metadata;
}

std::string LabelledLogReader::meta(const std::string& key, const std::string& fallback) const {
  for (const auto& kv : impl_->metadata) {
    if (kv.first == key) return kv.second;
  }
  return fallback;
}

float LabelledLogReader::nominal_rate_hz() const {
  const std::string rate = meta("rate_hz");
  char* end = nullptr;
  const double hz = std::strtod(rate.c_str(), &end);
  const bool ok = !rate.empty() && end != nullptr && *end == '\0' && hz > 0.0 && std::isfinite(static_cast<float>(hz));
  return ok ? static_cast<float>(hz) : 0.0f;
}

const std::vector<std::string>& LabelledLogReader::columns() const { return impl_->columns; }

bool LabelledLogReader::has_column(const std::string& name) const {
  for (const auto& c : impl_->columns) {
    if (c == name) return true;
  }
  return false;
}

bool LabelledLogReader::has_truth() const { return impl_->group_present[fmt::kTruth]; }
bool LabelledLogReader::has_gyro() const { return impl_->group_present[fmt::kGyro]; }
bool LabelledLogReader::has_mag() const { return impl_->group_present[fmt::kMag]; }
const ReaderStats& LabelledLogReader::stats() const { return impl_->stats; }
const std::string& LabelledLogReader::error() const { return impl_->error; }
const std::string& LabelledLogReader::name() const { return impl_->name; }

void LabelledLogReader::set_diagnostic_sink(DiagnosticSink sink) { impl_->sink = std::move(sink); }

std::string LabelledLogReader::summary() const {
  try {
    const Impl& d = *impl_;
    std::string s = d.name + ": " + std::to_string(d.stats.rows) + " rows read, " +
                    std::to_string(d.stats.skipped) + " skipped";
    if (d.stats.skipped > 0) {
      s += " (first at line " + std::to_string(d.first_skip_line) + ": " + d.first_skip_reason + ")";
    }
    if (!d.error.empty()) s += "; error: " + d.error;
    return s;
  } catch (...) {
    return std::string();
  }
}

}  // namespace kinema::log

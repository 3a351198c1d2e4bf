// kinema CLI — one JSON object per line (JSON Lines), flushed per line so a
// reader of the pipe sees each event as soon as it is emitted.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace kinema::cli {

class JsonLine {
 public:
  explicit JsonLine(std::FILE* out = stdout) : out_(out) { buf_.reserve(256); buf_ = "{"; }
  JsonLine& str(std::string_view key, std::string_view value);
  JsonLine& num(std::string_view key, double value, int decimals = 6);
  JsonLine& integer(std::string_view key, int64_t value);
  JsonLine& boolean(std::string_view key, bool value);
  /// Seconds from microseconds, with the microsecond resolution kept.
  JsonLine& time(std::string_view key, int64_t t_us);
  /// A nested object or array written by the caller, inserted verbatim.
  JsonLine& raw(std::string_view key, std::string_view json);
  /// Closes the object, writes it with a newline and flushes.
  void write();
  const std::string& text() const { return buf_; }

 private:
  void key(std::string_view k);
  std::FILE* out_;
  std::string buf_;
  bool first_ = true;
};

/// Writes `text` to the file `path` (a --json FILE). False, with "WHO: cannot
/// write PATH (reason)" on stderr, when it cannot be opened, written or closed
/// (a full disk shows only at the write or the close).
bool write_text_file(const std::string& path, const std::string& text, const char* who);

/// `s` as a JSON string literal, with quotes and escapes.
std::string json_quote(std::string_view s);

}  // namespace kinema::cli

#include "apps/kinema/json_writer.hpp"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstring>

namespace kinema::cli {

bool write_text_file(const std::string& path, const std::string& text, const char* who) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "w");
  bool ok = f != nullptr && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (f != nullptr && std::fclose(f) != 0) ok = false;
  if (!ok) {
    std::fprintf(stderr, "%s: cannot write %s (%s)\n", who, path.c_str(), errno != 0 ? std::strerror(errno) : "write error");
  }
  return ok;
}

std::string json_quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(c));
          out += esc;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

void JsonLine::key(std::string_view k) {
  if (!first_) buf_ += ',';
  first_ = false;
  buf_ += json_quote(k);
  buf_ += ':';
}

JsonLine& JsonLine::str(std::string_view k, std::string_view value) {
  key(k);
  buf_ += json_quote(value);
  return *this;
}

JsonLine& JsonLine::num(std::string_view k, double value, int decimals) {
  key(k);
  if (!std::isfinite(value)) {
    buf_ += "null";  // JSON has no NaN or Inf
    return *this;
  }
  char tmp[64];
  std::snprintf(tmp, sizeof tmp, "%.*f", decimals, value);
  buf_ += tmp;
  return *this;
}

JsonLine& JsonLine::integer(std::string_view k, int64_t value) {
  key(k);
  buf_ += std::to_string(value);
  return *this;
}

JsonLine& JsonLine::boolean(std::string_view k, bool value) {
  key(k);
  buf_ += value ? "true" : "false";
  return *this;
}

JsonLine& JsonLine::time(std::string_view k, int64_t t_us) {
  key(k);
  char tmp[40];
  const char* sign = t_us < 0 ? "-" : "";
  const uint64_t mag = t_us < 0 ? static_cast<uint64_t>(-(t_us + 1)) + 1 : static_cast<uint64_t>(t_us);
  std::snprintf(tmp, sizeof tmp, "%s%" PRIu64 ".%06" PRIu64, sign, mag / 1000000u, mag % 1000000u);
  buf_ += tmp;
  return *this;
}

JsonLine& JsonLine::raw(std::string_view k, std::string_view json) {
  key(k);
  buf_ += json;
  return *this;
}

void JsonLine::write() {
  buf_ += "}\n";
  std::fwrite(buf_.data(), 1, buf_.size(), out_);
  std::fflush(out_);
}

}  // namespace kinema::cli

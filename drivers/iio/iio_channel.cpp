#include "drivers/iio/iio_channel.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace kinema::iio {

namespace {
constexpr unsigned kMaxStorageBits = 64;
}  // namespace

bool parse_scan_type(const std::string& text, ScanType& out) {
  ScanType t;
  char endian[3] = {0, 0, 0};
  char sign = 0;
  unsigned bits = 0, storage = 0, repeat = 1, shift = 0;
  int consumed = 0;
  // With repeat: "le:s16/16X3>>0"; without: "le:s16/16>>0".
  if (std::sscanf(text.c_str(), "%2[bl]e:%c%u/%uX%u>>%u%n", endian, &sign, &bits, &storage, &repeat, &shift,
                  &consumed) == 6) {
  } else if (std::sscanf(text.c_str(), "%2[bl]e:%c%u/%u>>%u%n", endian, &sign, &bits, &storage, &shift,
                         &consumed) == 5) {
    repeat = 1;
  } else {
    return false;
  }
  // Anything after the shift but a newline is not ours.
  for (size_t i = static_cast<size_t>(consumed); i < text.size(); ++i) {
    if (text[i] != '\n' && text[i] != ' ') return false;
  }
  if ((endian[0] != 'b' && endian[0] != 'l') || (sign != 's' && sign != 'u')) return false;
  if (storage == 0 || storage % 8 != 0 || storage > kMaxStorageBits || bits == 0 || bits > storage ||
      shift + bits > storage || repeat == 0) {
    return false;
  }
  t.big_endian = endian[0] == 'b';
  t.is_signed = sign == 's';
  t.bits = bits;
  t.storage_bits = storage;
  t.shift = shift;
  t.repeat = repeat;
  out = t;
  return true;
}

size_t layout_scan(std::vector<ScanChannel>& channels) {
  std::sort(channels.begin(), channels.end(),
            [](const ScanChannel& a, const ScanChannel& b) { return a.index < b.index; });
  size_t bytes = 0, largest = 0;
  for (ScanChannel& c : channels) {
    const size_t align = c.type.storage_bytes();
    if (align == 0) return 0;
    bytes = (bytes + align - 1) / align * align;
    c.byte_offset = bytes;
    bytes += align * c.type.repeat;
    largest = std::max(largest, align);
  }
  if (largest == 0) return 0;
  return (bytes + largest - 1) / largest * largest;
}

int64_t decode_raw(const ScanChannel& c, const uint8_t* scan, unsigned element) {
  const size_t n = c.type.storage_bytes();
  const uint8_t* p = scan + c.byte_offset + element * n;
  uint64_t v = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t byte = c.type.big_endian ? i : n - 1 - i;
    v = v << 8 | p[byte];
  }
  v >>= c.type.shift;
  if (c.type.bits < kMaxStorageBits) {
    const uint64_t mask = (uint64_t{1} << c.type.bits) - 1;
    v &= mask;
    if (c.type.is_signed && (v >> (c.type.bits - 1)) & 1u) v |= ~mask;  // sign-extend
  }
  int64_t out;
  std::memcpy(&out, &v, sizeof out);
  return out;
}

bool parse_channel_name(const std::string& name, std::string& kind, int& axis) {
  if (name.compare(0, 3, "in_") != 0 || name.size() <= 3) return false;
  std::string rest = name.substr(3);
  axis = -1;
  if (rest.size() > 2 && rest[rest.size() - 2] == '_') {
    const char a = rest.back();
    if (a == 'x' || a == 'y' || a == 'z') {
      axis = a - 'x';
      rest.resize(rest.size() - 2);
    }
  }
  kind = rest;
  return true;
}

}  // namespace kinema::iio

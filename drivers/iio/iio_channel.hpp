// kinema — IIO scan elements: the `_type` description of a channel in a
// buffer scan, the layout of a whole scan, and decoding a packed scan.
// Format and layout rules: Linux Documentation/ABI/testing/sysfs-bus-iio
// ("in_voltageY_type": [be|le]:[s|u]bits/storagebits[Xrepeat]>>shift) and
// Documentation/driver-api/iio/buffers.rst (each element aligned to its own
// storage size, the timestamp an s64 aligned to 8; the kernel's
// iio_compute_scan_bytes() also pads the scan to its largest element).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace kinema::iio {

struct ScanType {
  bool big_endian = false;
  bool is_signed = false;
  unsigned bits = 0;          ///< significant bits
  unsigned storage_bits = 0;  ///< bits the element occupies (8, 16, 32, 64)
  unsigned shift = 0;         ///< right shift before masking to `bits`
  unsigned repeat = 1;        ///< values of this channel in one element group
  size_t storage_bytes() const { return storage_bits / 8; }
};

/// Parses "le:s16/16>>0", "be:s12/16>>4", "le:s16/16X3>>0". False when malformed.
bool parse_scan_type(const std::string& text, ScanType& out);

/// One enabled channel of a scan.
struct ScanChannel {
  std::string name;     ///< "in_accel_x", "in_timestamp"
  std::string kind;     ///< "accel", "anglvel", "magn", "pressure", "timestamp", ...
  int axis = -1;        ///< 0, 1, 2 for _x, _y, _z; -1 for none
  unsigned index = 0;   ///< scan_elements/<name>_index
  ScanType type;
  double scale = 1.0;   ///< SI = (raw + offset) * scale (IIO units)
  double offset = 0.0;
  size_t byte_offset = 0;  ///< filled by layout_scan
};

/// Sorts the channels by index, sets each byte_offset, returns the scan size
/// in bytes (0 for no channel or an invalid type).
size_t layout_scan(std::vector<ScanChannel>& channels);

/// The raw integer of value `element` (0..repeat-1) of channel `c` in `scan`.
int64_t decode_raw(const ScanChannel& c, const uint8_t* scan, unsigned element = 0);
/// (raw + offset) * scale.
inline double decode_value(const ScanChannel& c, const uint8_t* scan, unsigned element = 0) {
  return (static_cast<double>(decode_raw(c, scan, element)) + c.offset) * c.scale;
}

/// Splits "in_accel_x" into kind "accel" and axis 0; "in_timestamp" into
/// "timestamp", -1. False for a name that is not "in_...".
bool parse_channel_name(const std::string& name, std::string& kind, int& axis);

}  // namespace kinema::iio

// kinema — private to drivers/log: the column table of kinema-log 1, shared by
// the reader and the writer so that names, canonical order and column groups
// are stated once.
#pragma once
#include <array>
#include <cstddef>
#include <string_view>

namespace kinema::log::format {

inline constexpr std::string_view kFormatKey = "format";
inline constexpr std::string_view kFormatValue = "kinema-log 1";

/// Known columns, in the canonical order the writer emits them.
enum Field : int {
  kT, kAx, kAy, kAz, kGx, kGy, kGz, kMx, kMy, kMz, kP,
  kQw, kQx, kQy, kQz, kMoving, kLabel, kEvent, kFieldCount
};

inline constexpr std::array<std::string_view, kFieldCount> kFieldNames = {
    "t",  "ax", "ay", "az", "gx", "gy", "gz", "mx", "my", "mz", "p",
    "true_qw", "true_qx", "true_qy", "true_qz", "true_moving", "label", "event"};

/// A run of consecutive fields that must be complete or entirely empty in a row.
struct Group {
  std::string_view name;
  int first;  ///< first Field of the group
  int size;   ///< number of consecutive fields
};

enum GroupId : int { kAccel, kGyro, kMag, kPressure, kTruth, kGroupCount };

inline constexpr std::array<Group, kGroupCount> kGroups = {{
    {"accel", kAx, 3},
    {"gyro", kGx, 3},
    {"mag", kMx, 3},
    {"pressure", kP, 1},
    {"truth", kQw, 4},
}};

/// The Field of a column name, or -1 for a column this format does not know.
constexpr int field_of(std::string_view name) {
  for (int f = 0; f < kFieldCount; ++f) {
    if (kFieldNames[static_cast<std::size_t>(f)] == name) return f;
  }
  return -1;
}

}  // namespace kinema::log::format

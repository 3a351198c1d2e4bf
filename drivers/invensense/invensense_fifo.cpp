#include "drivers/invensense/invensense_fifo.hpp"

namespace kinema::invensense {

namespace {
int16_t be16(const uint8_t* p) { return static_cast<int16_t>(static_cast<uint16_t>(p[0] << 8 | p[1])); }
}  // namespace

size_t pick_range(const float* ranges, size_t n, float want) {
  for (size_t i = 0; i < n; ++i) {
    if (ranges[i] >= want) return i;
  }
  return n - 1;
}

size_t pick_bandwidth(const float* bandwidths_hz, size_t first, size_t last, float target_hz) {
  size_t best = last + 1;
  for (size_t i = first; i <= last; ++i) {
    if (bandwidths_hz[i] <= target_hz && (best > last || bandwidths_hz[i] > bandwidths_hz[best])) best = i;
  }
  if (best <= last) return best;
  best = first;
  for (size_t i = first; i <= last; ++i) {
    if (bandwidths_hz[i] < bandwidths_hz[best]) best = i;
  }
  return best;
}

source::ChipStatus read_frames(i2c::RegisterDevice& dev, const FifoRegisters& regs,
                               const FifoScale& scale, std::vector<ImuSample>& out,
                               std::string& error, std::vector<uint8_t>* ext_out) {
  const size_t frame_bytes = kFrameBytes + regs.ext_bytes;
  const size_t burst_bytes = (kMaxMessageBytes / frame_bytes) * frame_bytes;
  if (ext_out != nullptr) ext_out->clear();
  uint8_t count_bytes[2];
  int rc = dev.read(regs.count_high, count_bytes, 2);
  if (rc != 0) {
    error = dev.name() + ": FIFO count: " + i2c::describe_errno(rc);
    return source::ChipStatus::kIoError;
  }
  const size_t count = static_cast<size_t>((count_bytes[0] & regs.count_high_mask) << 8 | count_bytes[1]);
  // A full FIFO has overwritten (or refused) samples: what is in it no longer
  // lines up with time, so it is dropped, never decoded.
  if (count + frame_bytes > regs.capacity_bytes) {
    error = dev.name() + ": FIFO full (" + std::to_string(count) + " bytes)";
    return source::ChipStatus::kOverflow;
  }
  if (count % frame_bytes != 0) {
    error = dev.name() + ": FIFO count " + std::to_string(count) + " is not a whole number of frames";
    return source::ChipStatus::kBadData;
  }
  uint8_t buf[kMaxMessageBytes];
  size_t left = count;
  const size_t first_new = out.size();
  while (left > 0) {
    const size_t n = left < burst_bytes ? left : burst_bytes;
    rc = dev.read(regs.read_write, buf, n);
    if (rc != 0) {
      out.resize(first_new);
      if (ext_out != nullptr) ext_out->clear();
      error = dev.name() + ": FIFO read: " + i2c::describe_errno(rc);
      return source::ChipStatus::kIoError;
    }
    for (size_t off = 0; off < n; off += frame_bytes) {
      const uint8_t* f = buf + off;
      ImuSample s;
      s.accel_mps2 = Vec3(be16(f), be16(f + 2), be16(f + 4)) * scale.accel_mps2_per_lsb;
      s.gyro_rps = Vec3(be16(f + 6), be16(f + 8), be16(f + 10)) * scale.gyro_rps_per_lsb;
      s.has_gyro = true;
      out.push_back(s);
      if (ext_out != nullptr) ext_out->insert(ext_out->end(), f + kFrameBytes, f + frame_bytes);
    }
    left -= n;
  }
  // A FIFO that drains: after reading `count` bytes fewer are left than were
  // read, as a burst at 400 kHz takes 22.5 us a byte while at most 1 kHz x
  // 12 bytes arrive (a quarter as fast); from two frames on that holds even
  // with a frame arriving mid-read. A count that does not drop means a stuck
  // FIFO whose bytes are not data (an empty FIFO reads a fixed pattern).
  if (count >= kStuckCheckFrames * frame_bytes) {
    if ((rc = dev.read(regs.count_high, count_bytes, 2)) != 0) {
      out.resize(first_new);
      error = dev.name() + ": FIFO count: " + i2c::describe_errno(rc);
      return source::ChipStatus::kIoError;
    }
    const size_t after = static_cast<size_t>((count_bytes[0] & regs.count_high_mask) << 8 | count_bytes[1]);
    if (after >= count) {
      out.resize(first_new);
      if (ext_out != nullptr) ext_out->clear();
      error = dev.name() + ": FIFO stuck (count " + std::to_string(count) + " before reading it, " +
              std::to_string(after) + " after)";
      return source::ChipStatus::kBadData;
    }
  }
  return source::ChipStatus::kOk;
}

}  // namespace kinema::invensense

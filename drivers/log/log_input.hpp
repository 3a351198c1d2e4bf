// kinema — private to drivers/log: the byte input under LabelledLogReader.
// Raw bytes from a file, stdin or memory, inflated when they start with the
// gzip magic. Kept apart so that the reader is only about lines and cells.
#pragma once
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

namespace kinema::log::input {

inline constexpr std::size_t kCompressedChunkBytes = 64 * 1024;
inline constexpr unsigned char kGzipMagic[2] = {0x1f, 0x8b};
/// zlib: 15-bit window, +16 = expect a gzip wrapper.
inline constexpr int kGzipWindowBits = 15 + 16;

/// Fixed-size byte buffer left uninitialised: reads fill it before any use,
/// and zeroing 256 KiB on every open would dominate the cost of small inputs.
class ByteBuffer {
 public:
  explicit ByteBuffer(std::size_t size) : bytes_(new char[size]), size_(size) {}
  char* data() { return bytes_.get(); }
  std::size_t size() const { return size_; }
  char operator[](std::size_t i) const { return bytes_[i]; }

 private:
  std::unique_ptr<char[]> bytes_;
  std::size_t size_;
};

/// Raw bytes from a FILE* (a file or stdin) or from a string in memory.
class RawInput {
 public:
  RawInput() = default;
  RawInput(const RawInput&) = delete;
  RawInput& operator=(const RawInput&) = delete;
  ~RawInput() { close(); }

  bool open_file(const std::string& path, std::string& error) {
    close();
    if (path == "-") {
      file_ = stdin;
      return true;
    }
    file_ = std::fopen(path.c_str(), "rb");
    if (file_ == nullptr) {
      error = std::strerror(errno);
      return false;
    }
    owns_file_ = true;
    return true;
  }

  void open_memory(std::string data) {
    close();
    memory_ = std::move(data);
    memory_pos_ = 0;
  }

  /// Up to `capacity` bytes; 0 means end of input or a read error (failed()).
  std::size_t read(char* dst, std::size_t capacity) {
    if (file_ != nullptr) {
      errno = 0;
      const std::size_t got = std::fread(dst, 1, capacity, file_);
      if (got == 0 && std::ferror(file_)) {
        failed_ = true;
        why_ = errno;  // EISDIR for a directory given as the file, EBADF for a closed stdin
      }
      return got;
    }
    const std::size_t left = memory_.size() - memory_pos_;
    const std::size_t got = left < capacity ? left : capacity;
    std::memcpy(dst, memory_.data() + memory_pos_, got);
    memory_pos_ += got;
    return got;
  }

  bool failed() const { return failed_; }
  /// "read error", with the system's reason when it gave one.
  std::string failure() const {
    return why_ != 0 ? std::string("read error (") + std::strerror(why_) + ")" : std::string("read error");
  }

  void close() {
    if (owns_file_) std::fclose(file_);
    file_ = nullptr;
    owns_file_ = false;
    failed_ = false;
    why_ = 0;
    memory_.clear();
    memory_pos_ = 0;
  }

 private:
  std::FILE* file_ = nullptr;
  bool owns_file_ = false;
  bool failed_ = false;
  int why_ = 0;  ///< errno of the failed read
  std::string memory_;
  std::size_t memory_pos_ = 0;
};

/// Decoded bytes: the raw input as is, or inflated when it starts with the
/// gzip magic. Concatenated gzip members are read as one stream, as gzip does.
class Decoder {
 public:
  Decoder() : chunk_(kCompressedChunkBytes) {}
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;
  ~Decoder() { end_inflate(); }

  RawInput& raw() { return raw_; }

  /// Looks at the first bytes to choose plain or gzip. False with `error` set
  /// when zlib cannot start.
  bool start(std::string& error) {
    end_inflate();
    chunk_len_ = 0;
    chunk_pos_ = 0;
    member_done_ = false;
    // A pipe may deliver a single byte first: read until the magic can be judged.
    while (chunk_len_ < sizeof kGzipMagic) {
      const std::size_t got = raw_.read(chunk_.data() + chunk_len_, chunk_.size() - chunk_len_);
      if (got == 0) break;
      chunk_len_ += got;
    }
    if (raw_.failed()) {
      error = raw_.failure();
      return false;
    }
    gzip_ = chunk_len_ >= sizeof kGzipMagic &&
            static_cast<unsigned char>(chunk_[0]) == kGzipMagic[0] &&
            static_cast<unsigned char>(chunk_[1]) == kGzipMagic[1];
    if (!gzip_) return true;
    stream_ = z_stream{};
    if (inflateInit2(&stream_, kGzipWindowBits) != Z_OK) {
      error = "zlib inflateInit2 failed";
      return false;
    }
    inflating_ = true;
    stream_.next_in = reinterpret_cast<Bytef*>(chunk_.data());
    stream_.avail_in = static_cast<uInt>(chunk_len_);
    return true;
  }

  /// Up to `capacity` decoded bytes; 0 at the end, with `error` set if the end
  /// is a failure (read error, corrupt or truncated gzip).
  std::size_t read(char* dst, std::size_t capacity, std::string& error) {
    return gzip_ ? inflate_into(dst, capacity, error) : read_plain(dst, capacity, error);
  }

 private:
  std::size_t read_plain(char* dst, std::size_t capacity, std::string& error) {
    if (chunk_pos_ < chunk_len_) {  // bytes peeked by start()
      const std::size_t left = chunk_len_ - chunk_pos_;
      const std::size_t n = left < capacity ? left : capacity;
      std::memcpy(dst, chunk_.data() + chunk_pos_, n);
      chunk_pos_ += n;
      return n;
    }
    const std::size_t got = raw_.read(dst, capacity);
    if (got == 0 && raw_.failed()) error = raw_.failure();
    return got;
  }

  bool refill() {
    const std::size_t got = raw_.read(chunk_.data(), chunk_.size());
    stream_.next_in = reinterpret_cast<Bytef*>(chunk_.data());
    stream_.avail_in = static_cast<uInt>(got);
    return got > 0;
  }

  std::size_t inflate_into(char* dst, std::size_t capacity, std::string& error) {
    stream_.next_out = reinterpret_cast<Bytef*>(dst);
    stream_.avail_out = static_cast<uInt>(capacity);
    while (stream_.avail_out == capacity) {
      if (member_done_) {
        if (stream_.avail_in == 0 && !refill()) break;
        // Bytes after a member that are not another member (zero padding from
        // some tools): ignored, as gzip(1) does.
        if (stream_.next_in[0] != kGzipMagic[0]) {
          stream_.avail_in = 0;
          finished_ = true;
          break;
        }
        inflateReset(&stream_);
        member_done_ = false;
      }
      if (finished_) break;
      if (stream_.avail_in == 0 && !refill()) {
        error = raw_.failed() ? raw_.failure() : "truncated gzip data";
        break;
      }
      const int rc = inflate(&stream_, Z_NO_FLUSH);
      if (rc == Z_STREAM_END) {
        member_done_ = true;
      } else if (rc != Z_OK) {
        error = std::string("corrupt gzip data (") +
                (stream_.msg != nullptr ? stream_.msg : "zlib error " + std::to_string(rc)) + ")";
        break;
      }
    }
    return capacity - stream_.avail_out;
  }

  void end_inflate() {
    if (inflating_) inflateEnd(&stream_);
    inflating_ = false;
    gzip_ = false;
    finished_ = false;
  }

  RawInput raw_;
  ByteBuffer chunk_;
  std::size_t chunk_len_ = 0, chunk_pos_ = 0;
  bool gzip_ = false, inflating_ = false, member_done_ = false, finished_ = false;
  z_stream stream_{};
};

}  // namespace kinema::log::input

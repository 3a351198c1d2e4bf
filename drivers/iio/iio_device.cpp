#include "drivers/iio/iio_device.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "drivers/iio/iio_channel.hpp"

namespace kinema::iio {

namespace {
constexpr const char* kDevicePrefix = "iio:device";
constexpr size_t kMaxAttributeBytes = 4096;

std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

int read_text(const std::string& path, std::string& out) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  char buf[kMaxAttributeBytes];
  out.clear();
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      ::close(fd);
      return e;
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return 0;
}

int write_text(const std::string& path, const std::string& value) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return errno;
  const std::string text = value + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  const int e = n < 0 ? errno : 0;
  ::close(fd);
  return e;
}

int read_trimmed(const std::string& path, std::string& out) {
  const int e = read_text(path, out);
  if (e != 0) return e;
  const size_t b = out.find_first_not_of(" \t\r\n");
  const size_t last = out.find_last_not_of(" \t\r\n");
  out = b == std::string::npos ? std::string() : out.substr(b, last - b + 1);
  return 0;
}

bool read_number(const std::string& path, double& out) {
  std::string t;
  if (read_trimmed(path, t) != 0 || t.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0') return false;
  out = v;
  return true;
}

std::vector<DeviceInfo> list_devices(const std::string& root) {
  std::vector<DeviceInfo> out;
  for (const std::string& entry : list_dir(root)) {
    if (entry.compare(0, std::string(kDevicePrefix).size(), kDevicePrefix) != 0) continue;
    DeviceInfo d;
    char* end = nullptr;
    const char* num = entry.c_str() + std::string(kDevicePrefix).size();
    d.index = static_cast<int>(std::strtol(num, &end, 10));
    if (end == num || *end != '\0') continue;
    d.sysfs_dir = root + "/" + entry;
    read_trimmed(d.sysfs_dir + "/name", d.name);
    d.has_buffer = file_exists(d.sysfs_dir + "/scan_elements") && file_exists(d.sysfs_dir + "/buffer");
    for (const std::string& f : list_dir(d.sysfs_dir + "/scan_elements")) {
      if (ends_with(f, "_en")) d.scan_elements.push_back(f.substr(0, f.size() - 3));
    }
    std::vector<std::string> names = d.scan_elements;
    for (const std::string& f : list_dir(d.sysfs_dir)) {
      if (ends_with(f, "_raw")) names.push_back(f.substr(0, f.size() - 4));
      if (ends_with(f, "_input")) names.push_back(f.substr(0, f.size() - 6));
    }
    for (const std::string& n : names) {
      std::string kind;
      int axis = -1;
      if (!parse_channel_name(n, kind, axis)) continue;
      d.has_accel |= kind == "accel";
      d.has_gyro |= kind == "anglvel";
      d.has_magn |= kind == "magn";
      d.has_pressure |= kind == "pressure";
    }
    out.push_back(std::move(d));
  }
  std::sort(out.begin(), out.end(), [](const DeviceInfo& a, const DeviceInfo& b) { return a.index < b.index; });
  return out;
}

bool find_device(const std::string& root, const std::string& which, DeviceInfo& out) {
  const std::vector<DeviceInfo> all = list_devices(root);
  char* end = nullptr;
  const long n = std::strtol(which.c_str(), &end, 10);
  const bool numeric = !which.empty() && end != nullptr && *end == '\0';
  for (const DeviceInfo& d : all) {
    if ((numeric && d.index == n) || (!numeric && d.name == which)) {
      out = d;
      return true;
    }
  }
  return false;
}

}  // namespace kinema::iio

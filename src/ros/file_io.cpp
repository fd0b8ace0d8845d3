// Atomic writers: temp file in the target's directory, fsync, rename over the target.
#include "pointwise_lio/ros/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace pointwise_lio::ros1 {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(errno));
}

void writeAll(int fd, const char* data, std::size_t size, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", path);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// Writes `content` to `path` atomically.
void writeAtomic(const std::string& path, const std::string& content) {
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail("cannot create a temporary file next to", path);
  try {
    writeAll(fd, content.data(), content.size(), tmp);
    if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) fail("cannot sync", tmp);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail("cannot close", tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    fail("cannot rename the temporary file to", path);
  }
  // Make the rename itself durable.
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace

std::string tumLine(const core::Odometry& o) {
  const Eigen::Quaterniond q = o.q_world_imu.normalized();
  char line[192];
  std::snprintf(line, sizeof(line), "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", o.t,
                o.p_world_imu.x(), o.p_world_imu.y(), o.p_world_imu.z(), q.x(), q.y(), q.z(),
                q.w());
  return line;
}

void writeTum(const std::string& path, const std::vector<core::Odometry>& odometry) {
  std::string text;
  text.reserve(odometry.size() * 96);
  for (const auto& o : odometry) text += tumLine(o);
  writeAtomic(path, text);
}

void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         << "WIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
         << "POINTS " << points.size() << "\nDATA binary\n";
  std::string content = header.str();
  const std::size_t offset = content.size();
  content.resize(offset + points.size() * 3 * sizeof(float));
  char* data = content.data() + offset;
  for (const auto& p : points) {
    const float xyz[3] = {p.x(), p.y(), p.z()};
    std::memcpy(data, xyz, sizeof(xyz));
    data += sizeof(xyz);
  }
  writeAtomic(path, content);
}

void writeTextFile(const std::string& path, const std::string& content) {
  writeAtomic(path, content);
}

void makeDirectories(const std::string& dir) {
  if (dir.empty()) return;
  std::string partial;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = dir.find('/', pos + 1);
    partial = dir.substr(0, pos);
    if (partial.empty()) continue;
    if (::mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) fail("cannot create", partial);
  }
  struct stat info {};
  if (::stat(dir.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    throw std::runtime_error("'" + dir + "' is not a directory");
  }
}

}  // namespace pointwise_lio::ros1

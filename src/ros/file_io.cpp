// Atomic writers: temp file in the target's directory, fsync, rename over the target.
#include "pointwise_lio/ros/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pointwise_lio::ros1 {
namespace {

constexpr std::size_t kBufferBytes = 64 * 1024;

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

// Creates "<path>.tmp.XXXXXX" and returns its descriptor; `tmp` receives its name.
int createTemporary(const std::string& path, std::string& tmp) {
  tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail("cannot create a temporary file next to", path);
  return fd;
}

// Syncs and closes `fd` (the file `tmp`) and renames it over `path`; removes `tmp` on failure.
void publishTemporary(int fd, const std::string& tmp, const std::string& path) {
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = saved;
    fail("cannot sync", tmp);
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

using ByteRange = std::pair<const char*, std::size_t>;

// Writes the byte ranges, one after the other, to `path` atomically.
void writeAtomicParts(const std::string& path, std::initializer_list<ByteRange> parts) {
  std::string tmp;
  const int fd = createTemporary(path, tmp);
  try {
    for (const auto& [data, size] : parts) writeAll(fd, data, size, tmp);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  publishTemporary(fd, tmp, path);
}

void writeAtomic(const std::string& path, const std::string& content) {
  writeAtomicParts(path, {{content.data(), content.size()}});
}

}  // namespace

TumPose toTumPose(const core::Odometry& o) {
  const Eigen::Quaterniond q = o.q_world_imu.normalized();
  TumPose pose;
  pose.t = o.t;
  pose.x = o.p_world_imu.x();
  pose.y = o.p_world_imu.y();
  pose.z = o.p_world_imu.z();
  pose.qx = q.x();
  pose.qy = q.y();
  pose.qz = q.z();
  pose.qw = q.w();
  return pose;
}

std::string tumLine(const TumPose& p) {
  char line[192];
  std::snprintf(line, sizeof(line), "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t, p.x, p.y, p.z,
                p.qx, p.qy, p.qz, p.qw);
  return line;
}

std::string tumLine(const core::Odometry& o) { return tumLine(toTumPose(o)); }

namespace {

template <class Pose>
void writeTumLines(const std::string& path, const std::vector<Pose>& poses) {
  std::string text;
  text.reserve(poses.size() * 96);
  for (const auto& pose : poses) text += tumLine(pose);
  writeAtomic(path, text);
}

}  // namespace

void writeTum(const std::string& path, const std::vector<core::Odometry>& odometry) {
  writeTumLines(path, odometry);
}

void writeTum(const std::string& path, const std::vector<TumPose>& poses) {
  writeTumLines(path, poses);
}

void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         << "WIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
         << "POINTS " << points.size() << "\nDATA binary\n";
  // The points are written straight from the vector (no second copy of the map in memory).
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be 3 packed floats");
  const std::string text = header.str();
  writeAtomicParts(path, {{text.data(), text.size()},
                          {reinterpret_cast<const char*>(points.data()),
                           points.size() * sizeof(Eigen::Vector3f)}});
}

TumStreamWriter::TumStreamWriter(const std::string& path) : path_(path) {
  fd_ = createTemporary(path, tmp_path_);
  buffer_.reserve(kBufferBytes);
}

TumStreamWriter::~TumStreamWriter() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(tmp_path_.c_str());
}

void TumStreamWriter::add(const core::Odometry& odometry) {
  if (fd_ < 0) throw std::runtime_error("TumStreamWriter: '" + path_ + "' already committed");
  buffer_ += tumLine(odometry);
  ++lines_;
  if (buffer_.size() >= kBufferBytes) flushBuffer();
}

void TumStreamWriter::flushBuffer() {
  writeAll(fd_, buffer_.data(), buffer_.size(), tmp_path_);
  buffer_.clear();
}

void TumStreamWriter::commit() {
  if (fd_ < 0) throw std::runtime_error("TumStreamWriter: '" + path_ + "' already committed");
  flushBuffer();
  const int fd = fd_;
  fd_ = -1;  // publishTemporary closes it (and removes the temporary file on failure)
  publishTemporary(fd, tmp_path_, path_);
}

TrajectorySpool::TrajectorySpool(const std::string& dir) : dir_(dir) {
  if (dir_.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    dir_ = tmp && *tmp ? tmp : "/tmp";
  }
  std::string name;
  fd_ = createTemporary(dir_ + "/.pointwise_lio_trajectory", name);
  ::unlink(name.c_str());  // anonymous from now on: freed on close, even after SIGKILL
  buffer_.reserve(kBufferBytes);
}

TrajectorySpool::~TrajectorySpool() {
  if (fd_ >= 0) ::close(fd_);
}

void TrajectorySpool::add(const TumPose& pose) {
  const std::string line = tumLine(pose);
  buffer_ += line;
  bytes_ += line.size();
  ++lines_;
  if (buffer_.size() >= kBufferBytes) flush();
}

void TrajectorySpool::flush() {
  writeAll(fd_, buffer_.data(), buffer_.size(), dir_ + " (trajectory spool)");
  buffer_.clear();
}

void TrajectorySpool::copyTo(const std::string& path, std::uint64_t bytes) const {
  std::string tmp;
  const int out = createTemporary(path, tmp);
  try {
    std::vector<char> chunk(kBufferBytes);
    for (std::uint64_t offset = 0; offset < bytes;) {
      const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(
          chunk.size(), bytes - offset));
      const ssize_t n = ::pread(fd_, chunk.data(), want, static_cast<off_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (n == 0) errno = EIO;  // shorter than flushed: cannot happen unless truncated
        fail("cannot read the trajectory spool in", dir_);
      }
      writeAll(out, chunk.data(), static_cast<std::size_t>(n), tmp);
      offset += static_cast<std::uint64_t>(n);
    }
  } catch (...) {
    ::close(out);
    ::unlink(tmp.c_str());
    throw;
  }
  publishTemporary(out, tmp, path);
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

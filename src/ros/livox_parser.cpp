// Livox CustomMsg wire format (ROS 1 serialization, little-endian):
//   Header: uint32 seq, uint32 sec, uint32 nsec, uint32 len + frame_id bytes
//   uint64 timebase, uint32 point_num, uint8 lidar_id, uint8[3] rsvd,
//   uint32 n, n x {uint32 offset_time, float32 x y z, uint8 reflectivity tag line} (19 B each)
#include "livox_parser.hpp"

#include <cstring>

namespace pointwise_lio::ros1::detail {
namespace {

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class T>
  bool next(T& value) {
    if (size_ - pos_ < sizeof(T)) return false;
    std::memcpy(&value, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool bytes(std::size_t n, std::string& out) {
    if (size_ - pos_ < n) return false;
    out.assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return true;
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

constexpr std::size_t kPointBytes = 19;

}  // namespace

std::string parseLivoxCustomMsg(const std::uint8_t* data, std::size_t size, LivoxScan& out) {
  out = LivoxScan{};
  if (data == nullptr && size > 0) return "Livox CustomMsg: no data";
  Reader in(data, size);
  std::uint32_t seq = 0, sec = 0, nsec = 0, frame_len = 0;
  if (!in.next(seq) || !in.next(sec) || !in.next(nsec) || !in.next(frame_len)) {
    return "Livox CustomMsg truncated in the header (" + std::to_string(size) + " B)";
  }
  if (!in.bytes(frame_len, out.frame_id)) {
    return "Livox CustomMsg frame_id length " + std::to_string(frame_len) + " exceeds the data";
  }
  out.header_stamp_s = sec + 1e-9 * nsec;
  std::uint8_t lidar_id = 0, rsvd[3] = {0, 0, 0};
  std::uint32_t count = 0;
  if (!in.next(out.timebase_ns) || !in.next(out.point_num) || !in.next(lidar_id) ||
      !in.next(rsvd) || !in.next(count)) {
    return "Livox CustomMsg truncated before the points";
  }
  if (in.remaining() / kPointBytes < count) {
    return "Livox CustomMsg declares " + std::to_string(count) + " points but holds only " +
           std::to_string(in.remaining() / kPointBytes);
  }
  out.points.resize(count);
  for (auto& p : out.points) {
    in.next(p.offset_time);
    in.next(p.x);
    in.next(p.y);
    in.next(p.z);
    in.next(p.reflectivity);
    in.next(p.tag);
    in.next(p.line);
  }
  if (in.remaining() != 0) {
    return "Livox CustomMsg has " + std::to_string(in.remaining()) +
           " trailing bytes: not the CustomMsg layout";
  }
  return "";
}

}  // namespace pointwise_lio::ros1::detail

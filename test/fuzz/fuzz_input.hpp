// Fuzz input encoding shared by the harnesses and the seed writer: a little-endian byte reader
// that yields zeros once the input is exhausted (so every byte string is a valid input), the
// matching writer, and the adapter configurations the harnesses cycle through.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "pointwise_lio/ros/input_config.hpp"

namespace pointwise_lio::fuzz {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class T>
  T next() {
    T value{};
    const std::size_t n = std::min(sizeof(T), remaining());
    std::memcpy(&value, data_ + pos_, n);  // missing bytes stay zero
    pos_ += n;
    return value;
  }
  std::string text(std::size_t n) {
    n = std::min(n, remaining());
    std::string out(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return out;
  }
  std::vector<std::uint8_t> rest() {
    std::vector<std::uint8_t> out(data_ + pos_, data_ + size_);
    pos_ = size_;
    return out;
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

class ByteWriter {
 public:
  template <class T>
  void put(T value) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void text(const std::string& s) { bytes.insert(bytes.end(), s.begin(), s.end()); }
  void raw(const std::vector<std::uint8_t>& b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
  std::vector<std::uint8_t> bytes;
};

/// Adapter configurations a harness input selects with 3 bits: every time_field / time_unit /
/// time_reference / lidar_kind / stamp / body_box branch is reachable.
struct AdapterSetup {
  ros1::CloudInputConfig cloud;
  double min_range_m = 0.0;
  double max_range_m = 1e30;
};

inline AdapterSetup adapterSetup(unsigned index) {
  AdapterSetup s;
  auto& c = s.cloud;
  switch (index % 8) {
    case 0: break;  // all "auto", the shipped default
    case 1: c.time_field = "none"; s.min_range_m = 0.5; s.max_range_m = 150.0; break;
    case 2: c.time_unit = "ns"; c.time_reference = "relative"; break;
    case 3: c.time_reference = "absolute"; c.stamp = "end"; break;
    case 4: c.time_field = "none"; c.lidar_kind = "spinning"; c.stamp = "end"; break;
    case 5: c.time_unit = "s"; c.body_box = {-1, -1, -1, 1, 1, 1}; break;
    case 6: c.time_field = "t"; c.lidar_kind = "solid_state"; break;
    default: c.time_unit = "us"; c.scan_period_s = 0.05; s.min_range_m = 1.0; break;
  }
  return s;
}

}  // namespace pointwise_lio::fuzz

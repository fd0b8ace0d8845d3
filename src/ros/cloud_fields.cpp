// PointCloud2 layout checks: every way a driver (or a cable glitch) can get the metadata wrong
// gives one clear sentence instead of a read past the buffer.
#include "cloud_fields.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

namespace pointwise_lio::ros1::detail {
namespace {

bool hostIsBigEndian() {
  const std::uint16_t probe = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

template <class T>
double load(const std::uint8_t* p, bool swap) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<double>(value);
}

const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& msg,
                                         const std::string& name) {
  for (const auto& f : msg.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

const sensor_msgs::PointField* findFirst(const sensor_msgs::PointCloud2& msg,
                                         std::initializer_list<const char*> names) {
  for (const char* name : names) {
    if (const auto* f = findField(msg, name)) return f;
  }
  return nullptr;
}

std::string describe(const sensor_msgs::PointField& f) {
  std::ostringstream out;
  out << f.name << ":" << datatypeName(f.datatype) << "@" << f.offset;
  if (f.count != 1) out << "x" << f.count;
  return out.str();
}

// Checks the field against the point and fills the reader; "" or the error.
std::string bindField(const sensor_msgs::PointField& f, const sensor_msgs::PointCloud2& msg,
                      FieldReader& reader) {
  const std::size_t size = datatypeSize(f.datatype);
  if (size == 0) {
    return "field '" + f.name + "' has unknown datatype " + std::to_string(f.datatype) +
           " (PointField defines 1..8)";
  }
  if (f.count == 0) return "field '" + f.name + "' has count 0";
  if (static_cast<std::size_t>(f.offset) + size * f.count > msg.point_step) {
    return "field '" + describe(f) + "' ends at byte " +
           std::to_string(f.offset + size * f.count) + ", past point_step " +
           std::to_string(msg.point_step);
  }
  reader.present = true;
  reader.name = f.name;
  reader.offset = f.offset;
  reader.datatype = f.datatype;
  reader.swap_bytes = static_cast<bool>(msg.is_bigendian) != hostIsBigEndian();
  return "";
}

// "data size N B does not match width x height x point_step", with the product when it fits.
std::string sizeMismatch(const sensor_msgs::PointCloud2& msg, std::size_t expected_packed,
                         bool row_step_differs) {
  std::ostringstream out;
  out << "data size " << msg.data.size() << " B does not match width " << msg.width
      << " x height " << msg.height << " x point_step " << msg.point_step;
  if (expected_packed == 0) {
    out << " (more points than the data holds)";
  } else {
    out << " = " << expected_packed << " B";
  }
  if (row_step_differs) out << " (or row_step " << msg.row_step << " x height)";
  return out.str();
}

std::string checkSizes(const sensor_msgs::PointCloud2& msg, CloudLayout& layout) {
  layout.width = msg.width;
  layout.height = msg.height;
  layout.point_step = msg.point_step;
  layout.num_points = static_cast<std::size_t>(msg.width) * msg.height;  // < 2^64: no wrap
  if (layout.num_points == 0) {
    return "empty cloud (width " + std::to_string(msg.width) + " x height " +
           std::to_string(msg.height) + ")";
  }
  if (msg.point_step == 0) return "point_step is 0";
  // Refuse before any product can wrap: then num_points * point_step <= data size.
  const std::size_t size = msg.data.size();
  if (layout.num_points > size / msg.point_step) return sizeMismatch(msg, 0, false);
  const std::size_t packed = static_cast<std::size_t>(msg.width) * msg.point_step;
  const std::size_t expected_packed = layout.num_points * msg.point_step;
  layout.row_step = msg.row_step >= packed ? msg.row_step : packed;
  // row_step * height only when it cannot exceed the data (else it cannot match anyway).
  const bool rows_fit = layout.row_step <= size / msg.height;
  const std::size_t expected = rows_fit ? layout.row_step * msg.height : 0;
  if (size != expected && size != expected_packed) {
    return sizeMismatch(msg, expected_packed, !rows_fit || expected != expected_packed);
  }
  if (size == expected_packed) layout.row_step = packed;
  return "";
}

std::string checkOverlaps(const CloudLayout& layout) {
  std::vector<const FieldReader*> used;
  for (const auto* r : {&layout.x, &layout.y, &layout.z, &layout.intensity, &layout.ring,
                        &layout.time}) {
    if (r->present) used.push_back(r);
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    for (std::size_t j = i + 1; j < used.size(); ++j) {
      const auto* a = used[i];
      const auto* b = used[j];
      if (a->name == b->name) continue;  // e.g. intensity bound to the same field twice
      const std::size_t a_end = a->offset + datatypeSize(a->datatype);
      const std::size_t b_end = b->offset + datatypeSize(b->datatype);
      if (a->offset < b_end && b->offset < a_end) {
        return "fields '" + a->name + "' and '" + b->name + "' overlap in the point";
      }
    }
  }
  return "";
}

}  // namespace

double FieldReader::read(const std::uint8_t* point) const {
  const std::uint8_t* p = point + offset;
  switch (datatype) {
    case sensor_msgs::PointField::INT8: return load<std::int8_t>(p, false);
    case sensor_msgs::PointField::UINT8: return load<std::uint8_t>(p, false);
    case sensor_msgs::PointField::INT16: return load<std::int16_t>(p, swap_bytes);
    case sensor_msgs::PointField::UINT16: return load<std::uint16_t>(p, swap_bytes);
    case sensor_msgs::PointField::INT32: return load<std::int32_t>(p, swap_bytes);
    case sensor_msgs::PointField::UINT32: return load<std::uint32_t>(p, swap_bytes);
    case sensor_msgs::PointField::FLOAT32: return load<float>(p, swap_bytes);
    case sensor_msgs::PointField::FLOAT64: return load<double>(p, swap_bytes);
    default: return 0.0;
  }
}

const char* datatypeName(std::uint8_t datatype) {
  static const char* const names[] = {"unknown", "int8",   "uint8",   "int16",  "uint16",
                                      "int32",   "uint32", "float32", "float64"};
  return datatype <= 8 ? names[datatype] : "unknown";
}

std::size_t datatypeSize(std::uint8_t datatype) {
  static const std::size_t sizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  return datatype <= 8 ? sizes[datatype] : 0;
}

std::string parseCloudLayout(const sensor_msgs::PointCloud2& msg, const std::string& time_field,
                             CloudLayout& layout) {
  layout = CloudLayout{};
  std::ostringstream fields, signature;
  for (const auto& f : msg.fields) {
    fields << (fields.tellp() > 0 ? " " : "") << describe(f);
  }
  layout.fields_text = fields.str().empty() ? "(no fields)" : fields.str();
  signature << layout.fields_text << " step " << msg.point_step;
  layout.signature = signature.str();
  if (std::string error = checkSizes(msg, layout); !error.empty()) return error;

  const sensor_msgs::PointField* xyz[3] = {findField(msg, "x"), findField(msg, "y"),
                                           findField(msg, "z")};
  if (!xyz[0] || !xyz[1] || !xyz[2]) {
    return "cloud has no x, y, z fields (fields: " + layout.fields_text + ")";
  }
  FieldReader* readers[3] = {&layout.x, &layout.y, &layout.z};
  for (int i = 0; i < 3; ++i) {
    if (std::string error = bindField(*xyz[i], msg, *readers[i]); !error.empty()) return error;
  }
  // Optional fields: a broken one is left out rather than refusing the cloud.
  if (const auto* f = findFirst(msg, {"intensity", "reflectivity", "i"})) {
    if (!bindField(*f, msg, layout.intensity).empty()) layout.intensity = FieldReader{};
  }
  if (const auto* f = findFirst(msg, {"ring", "line", "channel", "laser_id"})) {
    if (!bindField(*f, msg, layout.ring).empty()) layout.ring = FieldReader{};
  }
  const sensor_msgs::PointField* time = nullptr;
  if (time_field == "auto") {
    time = findFirst(msg, {"t", "time", "timestamp", "offset_time", "time_stamp"});
  } else if (time_field != "none") {
    time = findField(msg, time_field);
    if (!time) {
      return "configured cloud/time_field '" + time_field + "' is not in the cloud (fields: " +
             layout.fields_text + ")";
    }
  }
  if (time) {
    if (std::string error = bindField(*time, msg, layout.time); !error.empty()) return error;
  }
  return checkOverlaps(layout);
}

}  // namespace pointwise_lio::ros1::detail

// XCDR1 ("plain CDR", OMG DDS-XTypes 1.3 §7.4.3.4): primitives aligned to their size (at most 8)
// counted from the end of the 4-byte encapsulation header (DDSI-RTPS 2.3 §10.5), strings as a
// uint32 length that includes the NUL, then the bytes. ROS 2's rmw writes sensor_msgs in it.
#include "cdr.hpp"

#include <cstring>

namespace inswb::detail::ros2 {
namespace {

class CdrReader {
 public:
  explicit CdrReader(std::string_view bytes) : bytes_(bytes) {}

  const char* open() {
    if (bytes_.size() < 4) return "fewer than 4 bytes: no CDR encapsulation header";
    const auto id =
        static_cast<unsigned>(static_cast<unsigned char>(bytes_[0]) << 8 | static_cast<unsigned char>(bytes_[1]));
    if (id == 0x0000 || id == 0x0001) {
      swap_ = (id == 0x0000) != is_big_endian_host();
      pos_ = 4;
      return nullptr;
    }
    if (id == 0x0002 || id == 0x0003) return "its encapsulation is PL_CDR (parameter lists), not ROS 2's plain CDR";
    if (id >= 0x0006 && id <= 0x000b) return "its encapsulation is XCDR2 (CDR2), not the XCDR1 ROS 2's rmw writes";
    return "unknown CDR encapsulation identifier (not 0x0000 CDR_BE or 0x0001 CDR_LE)";
  }

  template <typename T>
  bool get(T& v) {
    align(sizeof(T));
    if (pos_ > bytes_.size() || bytes_.size() - pos_ < sizeof(T)) return false;
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
    if (swap_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    std::memcpy(&v, raw, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }

  bool skip_doubles(std::size_t n) {
    align(8);
    if (pos_ > bytes_.size() || (bytes_.size() - pos_) / 8 < n) return false;
    pos_ += 8 * n;
    return true;
  }

  bool skip_string() {
    std::uint32_t length = 0;
    if (!get(length) || length > bytes_.size() - pos_) return false;
    pos_ += length;
    return true;
  }

  // Serializers pad a message to a multiple of 4 bytes; anything longer is another definition.
  bool at_end() const { return pos_ <= bytes_.size() && bytes_.size() - pos_ < 4; }

 private:
  static bool is_big_endian_host() {
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 0;
  }
  void align(std::size_t n) {
    const std::size_t body = pos_ - 4;
    pos_ += (n - body % n) % n;
  }

  std::string_view bytes_;
  std::size_t pos_ = 0;
  bool swap_ = false;
};

const char* decode_header(CdrReader& r, Stamp& stamp) {
  if (!r.get(stamp.sec) || !r.get(stamp.nanosec)) return "it ends inside header.stamp";
  if (stamp.nanosec >= 1'000'000'000u) return "header.stamp.nanosec is 10^9 or more: not a ROS time";
  if (!r.skip_string()) return "it ends inside header.frame_id (or its length runs past the message)";
  return nullptr;
}

bool get3(CdrReader& r, double* v) { return r.get(v[0]) && r.get(v[1]) && r.get(v[2]); }

}  // namespace

const char* decode(std::string_view bytes, ImuMessage& out) {
  CdrReader r(bytes);
  if (const char* why = r.open()) return why;
  if (const char* why = decode_header(r, out.stamp)) return why;
  if (!r.skip_doubles(4 + 9)) return "it ends inside orientation or its covariance";
  if (!get3(r, out.angular_velocity) || !r.skip_doubles(9)) return "it ends inside angular_velocity or its covariance";
  if (!get3(r, out.linear_acceleration) || !r.skip_doubles(9))
    return "it ends inside linear_acceleration or its covariance";
  if (!r.at_end()) return "bytes remain after linear_acceleration_covariance: another message definition";
  return nullptr;
}

const char* decode(std::string_view bytes, TemperatureMessage& out) {
  CdrReader r(bytes);
  if (const char* why = r.open()) return why;
  if (const char* why = decode_header(r, out.stamp)) return why;
  if (!r.get(out.temperature_degC) || !r.get(out.variance)) return "it ends inside temperature or variance";
  if (!r.at_end()) return "bytes remain after variance: another message definition";
  return nullptr;
}

}  // namespace inswb::detail::ros2

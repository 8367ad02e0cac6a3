// XCDR1 ("plain CDR", OMG DDS-XTypes 1.3 §7.4.3.4) through eProsima's Fast-CDR (Debian's
// libfastcdr-dev), the serializer of rmw_fastrtps, ROS 2's default middleware: primitives aligned
// to their size counted from the end of the 4-byte encapsulation header (DDSI-RTPS 2.3 §10.5),
// every read bounded by the buffer. The header is looked at first, so that XCDR2 and parameter
// lists are refused by name rather than misread.
#include "cdr.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

namespace inswb::detail::ros2 {
namespace {

namespace fastcdr = eprosima::fastcdr;

const char* check_encapsulation(std::string_view bytes) {
  if (bytes.size() < 4) return "fewer than 4 bytes: no CDR encapsulation header";
  const auto id =
      static_cast<unsigned>(static_cast<unsigned char>(bytes[0]) << 8 | static_cast<unsigned char>(bytes[1]));
  if (id == 0x0000 || id == 0x0001) return nullptr;
  if (id == 0x0002 || id == 0x0003) return "its encapsulation is PL_CDR (parameter lists), not ROS 2's plain CDR";
  if (id >= 0x0006 && id <= 0x000b) return "its encapsulation is XCDR2 (CDR2), not the XCDR1 ROS 2's rmw writes";
  return "unknown CDR encapsulation identifier (not 0x0000 CDR_BE or 0x0001 CDR_LE)";
}

// Fast-CDR reads from a mutable buffer type; it never writes while deserializing.
class Reader {
 public:
  explicit Reader(std::string_view bytes)
      : size_(bytes.size()),
        buffer_(const_cast<char*>(bytes.data()), bytes.size()),
        cdr_(buffer_, fastcdr::Cdr::DEFAULT_ENDIAN, fastcdr::Cdr::DDS_CDR) {
    cdr_.read_encapsulation();
  }
  fastcdr::Cdr& cdr() { return cdr_; }
  // Serializers pad a message to a multiple of 4 bytes; anything longer is another definition.
  bool at_end() const { return size_ - cdr_.getSerializedDataLength() < 4; }

 private:
  std::size_t size_;
  fastcdr::FastBuffer buffer_;
  fastcdr::Cdr cdr_;
};

const char* read_header(fastcdr::Cdr& cdr, Stamp& stamp, const char*& stage) {
  stage = "it ends inside header.stamp";
  cdr >> stamp.sec >> stamp.nanosec;
  if (stamp.nanosec >= 1'000'000'000u) return "header.stamp.nanosec is 10^9 or more: not a ROS time";
  stage = "it ends inside header.frame_id (or its length runs past the message)";
  std::uint32_t length = 0;
  cdr >> length;
  if (!cdr.jump(length)) return stage;
  return nullptr;
}

void read_vector(fastcdr::Cdr& cdr, double* v) { cdr.deserializeArray(v, 3); }
void skip_doubles(fastcdr::Cdr& cdr, std::size_t n) {
  double ignored[13];
  cdr.deserializeArray(ignored, n);
}

}  // namespace

const char* decode(std::string_view bytes, ImuMessage& out) {
  if (const char* why = check_encapsulation(bytes)) return why;
  const char* stage = "it ends inside its CDR encapsulation header";
  try {
    Reader r(bytes);
    fastcdr::Cdr& cdr = r.cdr();
    if (const char* why = read_header(cdr, out.stamp, stage)) return why;
    stage = "it ends inside orientation or its covariance";
    skip_doubles(cdr, 4 + 9);
    stage = "it ends inside angular_velocity or its covariance";
    read_vector(cdr, out.angular_velocity);
    skip_doubles(cdr, 9);
    stage = "it ends inside linear_acceleration or its covariance";
    read_vector(cdr, out.linear_acceleration);
    skip_doubles(cdr, 9);
    if (!r.at_end()) return "bytes remain after linear_acceleration_covariance: another message definition";
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return stage;
  }
  return nullptr;
}

const char* decode(std::string_view bytes, TemperatureMessage& out) {
  if (const char* why = check_encapsulation(bytes)) return why;
  const char* stage = "it ends inside its CDR encapsulation header";
  try {
    Reader r(bytes);
    fastcdr::Cdr& cdr = r.cdr();
    if (const char* why = read_header(cdr, out.stamp, stage)) return why;
    stage = "it ends inside temperature or variance";
    cdr >> out.temperature_degC >> out.variance;
    if (!r.at_end()) return "bytes remain after variance: another message definition";
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return stage;
  }
  return nullptr;
}

}  // namespace inswb::detail::ros2

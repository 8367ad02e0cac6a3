// NovAtel's CRC and raw IMU scale factors. Sources: OEM7 Commands and Logs Reference, "32-Bit
// CRC" and RAWIMUSX "Table: Raw IMU Scale Factors" (docs.novatel.com/OEM7/Content/SPAN_Logs/
// RAWIMUSX.htm); cross-checked against NovAtel's own ROS driver (novatel_oem7_driver oem7_imu.cpp).
#include <zlib.h>

#include <cmath>
#include <inswb/devices/error.hpp>
#include <inswb/devices/novatel.hpp>

namespace inswb {
namespace {

constexpr double kFoot = 0.3048;  // international foot [m]
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kArcsec = kDeg / 3600.0;
constexpr double kG0 = 9.80665;  // the standard g of Epson's mG unit
double p2(int e) { return std::ldexp(1.0, e); }

std::vector<NovatelImu> make_table() {
  const double hg_gyro = p2(-33);
  return {
      {1, "hg1700-ag11", hg_gyro, p2(-27) * kFoot, 100.0},
      {4, "hg1700-ag17", hg_gyro, p2(-26) * kFoot, 100.0},
      {5, "hg1900-ca29", hg_gyro, p2(-27) * kFoot, 100.0},
      {8, "ln200", p2(-19), p2(-14), 200.0},
      {11, "hg1700-ag58", hg_gyro, p2(-27) * kFoot, 100.0},
      {12, "hg1700-ag62", hg_gyro, p2(-26) * kFoot, 100.0},
      {13, "imar-fsas", 0.1 * p2(-8) * kArcsec, 0.05 * p2(-15), 200.0},
      {16, "kvh-cots", 0.1 / (3600.0 * 256.0), 0.05 * p2(-15), 100.0},
      {20, "hg1930-aa99", hg_gyro, p2(-27) * kFoot, 100.0},
      {26, "isa100c", 1.0e-9, 2.0e-8, 200.0},
      {27, "hg1900-ca50", hg_gyro, p2(-27) * kFoot, 100.0},
      {28, "hg1930-ca50", hg_gyro, p2(-27) * kFoot, 100.0},
      {31, "adis16488", 720.0 * p2(-31) * kDeg, 200.0 * p2(-31), 200.0},
      {32, "stim300", p2(-21) * kDeg, p2(-22), 125.0},
      {33, "kvh1750", 0.1 / (3600.0 * 256.0), 0.05 * p2(-15), 200.0},
      // Epson: the raw output is a rate (0.008 deg/s and 0.2 mG per 2^16 counts): ÷ rate.
      {41, "epson-g320", 0.008 * p2(-16) * kDeg / 125.0, 0.2 * p2(-16) * kG0 * 1e-3 / 125.0, 125.0},
      {52, "litef-microimu", 1.0e-9, 2.0e-8, 200.0},
      {56, "stim300d", p2(-21) * kDeg, p2(-22), 125.0},
      {58, "hg4930-an01", hg_gyro, p2(-29), 100.0},
      {61, "epson-g370", 0.0151515 * p2(-16) * kDeg / 200.0, 0.4 * p2(-16) * kG0 * 1e-3 / 200.0, 200.0},
      {62, "epson-g320-200hz", 0.008 * p2(-16) * kDeg / 200.0, 0.2 * p2(-16) * kG0 * 1e-3 / 200.0, 200.0},
      {68, "hg4930-an04", hg_gyro, p2(-29), 100.0},
  };
}

std::string known_words() {
  std::string s;
  for (const NovatelImu& i : novatel_imus()) s += (s.empty() ? "" : ", ") + std::string(i.word);
  return s;
}

}  // namespace

std::uint32_t novatel_crc32(const void* data, std::size_t size) {
  // zlib's crc32 is the same reflected CRC with pre- and post-inversion: starting it from
  // ~0 and inverting its result gives NovAtel's initial 0 and no final XOR.
  uLong crc = 0xFFFFFFFFUL;
  const auto* p = static_cast<const Bytef*>(data);
  while (size > 0) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = crc32(crc, p, chunk);
    p += chunk;
    size -= chunk;
  }
  return static_cast<std::uint32_t>(~crc & 0xFFFFFFFFUL);
}

const std::vector<NovatelImu>& novatel_imus() {
  static const std::vector<NovatelImu> table = make_table();
  return table;
}

const NovatelImu& novatel_imu(int code) {
  for (const NovatelImu& i : novatel_imus())
    if (i.code == code) return i;
  throw InputError("NovAtel IMU type " + std::to_string(code) + " has no scale factors in inswb's table (known: " +
                   known_words() + "); convert the log to CSV with the factors of your IMU");
}

const NovatelImu& parse_novatel_imu(const std::string& word) {
  for (const NovatelImu& i : novatel_imus())
    if (word == i.word || word == std::to_string(i.code)) return i;
  throw InputError("--imu-type '" + word + "' is not one of: " + known_words());
}

}  // namespace inswb

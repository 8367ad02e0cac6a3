// NovAtel OEM7 raw IMU logs: RAWIMUSX (ID 1462), RAWIMUX (1461), RAWIMUS (325) and RAWIMU (268),
// ASCII or binary, mixed with any other logs (skipped, their CRC still checked). Each record is one
// sample: increments of velocity and angle in counts, ordered Z, −Y, X (OEM7 RAWIMUSX log page).
// Sample time: the body's GNSS week and seconds (the IMU's own time of validity).
#include <cmath>
#include <inswb/devices/error.hpp>
#include <inswb/devices/novatel.hpp>
#include <optional>

#include "novatel_records.hpp"
#include "text_readers.hpp"
#include "text_scan.hpp"

namespace inswb::detail {
namespace {

struct RawImu {
  bool extended = false;  // SX / X: carries IMU Info and Type
  std::uint8_t info = 0;
  int type = -1;
  std::int64_t week = 0;
  std::int64_t sow_ns = 0;
  std::uint32_t status = 0;
  long long counts[6] = {};  // az, −ay, ax, gz, −gy, gx as in the log
};

bool is_raw_imu(const NovatelRecord& r, bool& extended) {
  if (r.is_binary()) {
    extended = r.message_id == kRawImuSX || r.message_id == kRawImuX;
    return extended || r.message_id == kRawImuS || r.message_id == kRawImu;
  }
  if (r.kind == NovatelRecord::Kind::kNmea) return false;
  extended = r.name == "RAWIMUSX" || r.name == "RAWIMUX";
  return extended || r.name == "RAWIMUS" || r.name == "RAWIMU";
}

RawImu parse_binary(const std::filesystem::path& path, const NovatelRecord& r, bool extended) {
  if (r.bytes.size() < 40)
    fail(path, r.number, 0, "raw IMU record body of " + std::to_string(r.bytes.size()) + " bytes, 40 expected");
  RawImu s;
  s.extended = extended;
  if (extended) {
    s.info = le<std::uint8_t>(r.bytes, 0);
    s.type = le<std::uint8_t>(r.bytes, 1);
    s.week = le<std::uint16_t>(r.bytes, 2);
  } else {
    s.week = le<std::uint32_t>(r.bytes, 0);
  }
  const double sow = le<double>(r.bytes, 4);
  if (!(sow >= 0.0 && sow < kGpsWeekSeconds))
    fail(path, r.number, 0, "seconds of week " + std::to_string(sow) + " outside [0, 604800)");
  s.sow_ns = static_cast<std::int64_t>(std::llround(sow * 1e9));
  s.status = le<std::uint32_t>(r.bytes, 12);
  for (int i = 0; i < 6; ++i) s.counts[i] = le<std::int32_t>(r.bytes, 16 + 4 * static_cast<std::size_t>(i));
  return s;
}

long long integer_field(const std::filesystem::path& path, const NovatelRecord& r, std::size_t i, const char* what) {
  long long v = 0;
  if (!parse_integer(r.body[i].text, v))
    fail(path, r.number, 0, std::string(what) + " '" + quote(r.body[i].text) + "' is not an integer");
  return v;
}

RawImu parse_ascii(const std::filesystem::path& path, const NovatelRecord& r, bool extended) {
  const std::size_t first = extended ? 2 : 0, expected = first + 9;
  if (r.body.size() != expected)
    fail(path, r.number, 0,
         std::string(r.name) + ": " + std::to_string(r.body.size()) + " fields, " + std::to_string(expected) +
             " expected");
  RawImu s;
  s.extended = extended;
  if (extended) {
    std::uint32_t info = 0;
    if (!parse_hex(r.body[0].text, info) || info > 0xFF)
      fail(path, r.number, 0, "IMU Info '" + quote(r.body[0].text) + "' is not a hex byte");
    s.info = static_cast<std::uint8_t>(info);
    s.type = static_cast<int>(integer_field(path, r, 1, "IMU Type"));
  }
  s.week = integer_field(path, r, first, "GNSS week");
  if (!parse_time_ns(r.body[first + 1].text, 1e9, s.sow_ns) || s.sow_ns < 0 ||
      s.sow_ns >= kGpsWeekSeconds * 1'000'000'000LL)
    fail(path, r.number, 0, "seconds of week '" + quote(r.body[first + 1].text) + "' is not a number in [0, 604800)");
  if (!parse_hex(r.body[first + 2].text, s.status))
    fail(path, r.number, 0, "IMU Status '" + quote(r.body[first + 2].text) + "' is not hex");
  for (int i = 0; i < 6; ++i) {
    s.counts[i] = integer_field(path, r, first + 3 + static_cast<std::size_t>(i), "increment");
    if (s.counts[i] < INT32_MIN || s.counts[i] > INT32_MAX)
      fail(path, r.number, 0, "increment " + std::to_string(s.counts[i]) + " does not fit the log's 32-bit Long");
  }
  return s;
}

}  // namespace

void read_novatel(const std::filesystem::path& path, std::string_view data, const ReadOptions& options,
                  ReadResult& out) {
  if (options.gyro_unit || options.accel_unit)
    fail(path, 0, 0,
         "NovAtel raw IMU logs carry counts of documented scale: drop --gyro-unit/--accel-unit (give --imu-type for "
         "RAWIMUS)");
  if (options.rate_hz) fail(path, 0, 0, "NovAtel raw IMU logs carry their own GPS time: drop --rate");
  out.log.time_base = TimeBase::kGps;
  std::array<bool, kChannelCount> present;
  present.fill(true);
  LogBuilder builder(out, present, data.size() / 48);
  NovatelScanner scanner(data, path);
  NovatelRecord r;
  const NovatelImu* imu = options.novatel_imu ? &novatel_imu(*options.novatel_imu) : nullptr;
  double values[kChannelCount] = {};
  const long columns[kChannelCount] = {};
  std::size_t raw_records = 0, records = 0;
  while (scanner.next(r)) {
    ++records;
    bool extended = false;
    const bool raw = is_raw_imu(r, extended);
    if (!r.crc_ok) {
      // A record that fails its CRC cannot be trusted to be what its name says: no sample.
      out.anomalies.push_back(
          {LogAnomaly::Kind::kBadChecksum, out.log.size(), r.number, 0, out.log.size() ? out.log.t_ns.back() : 0, 0});
      continue;
    }
    if (!raw) continue;
    ++raw_records;
    const RawImu s = r.is_binary() ? parse_binary(path, r, extended) : parse_ascii(path, r, extended);
    if (s.week < 0 || s.week > 9999)
      fail(path, r.number, 0, "GNSS week " + std::to_string(s.week) + " is not a GPS week number");
    if (s.extended) {
      const NovatelImu* found = nullptr;
      try {
        found = &novatel_imu(s.type);
      } catch (const InputError& e) {
        const std::string name = r.is_binary()
                                     ? std::string(r.message_id == kRawImuSX ? "RAWIMUSX" : "RAWIMUX") + " (binary)"
                                     : std::string(r.name);
        fail(path, r.number, 0, name + " record at byte " + std::to_string(r.offset) + ": " + e.what());
      }
      const NovatelImu& declared = *found;
      if (imu && imu->code != declared.code)
        fail(path, r.number, 0,
             std::string("the log's IMU Type is ") + declared.word + " (" + std::to_string(declared.code) + ")" +
                 (options.novatel_imu ? ", not the --imu-type given" : ", not the type of the records before"));
      imu = &declared;
    }
    // Z, −Y, X → X, Y, Z (the −Y fields undo their sign).
    values[3] = static_cast<double>(s.counts[2]);
    values[4] = -static_cast<double>(s.counts[1]);
    values[5] = static_cast<double>(s.counts[0]);
    values[0] = static_cast<double>(s.counts[5]);
    values[1] = -static_cast<double>(s.counts[4]);
    values[2] = static_cast<double>(s.counts[3]);
    builder.add(r.number, s.week * kGpsWeekSeconds * 1'000'000'000LL + s.sow_ns, 0, values, columns);
    out.log.imu_status.push_back(s.status);
    out.log.imu_error.push_back(static_cast<std::uint8_t>(s.info & 1u));
  }
  const std::size_t skipped = scanner.skipped_bytes();
  if (records == 0)
    fail(path, 0, 0,
         "no NovAtel record at all: " + std::to_string(skipped) +
             " bytes, none starting an ASCII (#NAMEA, %NAMEA), NMEA or binary (AA 44 12/13) record");
  if (raw_records == 0)
    fail(path, 0, 0,
         "no RAWIMUSX, RAWIMUX, RAWIMUS or RAWIMU records in this NovAtel log (" + std::to_string(records) +
             " other records" + (skipped ? ", " + std::to_string(skipped) + " bytes between them skipped)" : ")"));
  if (skipped > 0)
    out.log.notes.push_back(
        std::to_string(skipped) + " bytes between records skipped, the first at byte " +
        std::to_string(scanner.first_skipped_offset()) +
        " (receiver replies such as <OK, [COM1] prompts, another protocol's bytes), as NovAtel's decoder skips them");
  if (!imu)
    fail(path, 0, 0, "RAWIMUS/RAWIMU records carry no IMU type: give --imu-type (the scale factors depend on it)");
  out.log.device = std::string("NovAtel ") + imu->word + " (IMU Type " + std::to_string(imu->code) + ")";
  std::array<double, kChannelCount> factor{};
  for (int a = 0; a < 3; ++a) {
    factor[a] = imu->gyro_rad_per_lsb;
    factor[3 + a] = imu->accel_mps_per_lsb;
  }
  finish_log(out, options, factor, Signal::kIncrement, Signal::kIncrement);
}

}  // namespace inswb::detail

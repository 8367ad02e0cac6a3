// NovAtel OEM7 readers: NovAtel's own published records pin the CRC and the field conventions
// (so that our writer and reader cannot share a sign error), then round trips, broken files,
// the time window in GPS seconds and the site from BESTPOS and GGA.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/novatel.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/site_source.hpp>
#include <inswb/devices/units.hpp>
#include <string>

#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;
using testsupport::write_text;

// The ASCII examples of the OEM7 RAWIMUSX, RAWIMUS and RAWIMUX log pages (docs.novatel.com).
const char* kDocRawImuSx =
    "%RAWIMUSXA,2209,491674.014;04,41,2209,491674.013699,ea59fe00,329308016,-2706935,4508389,196192,417138,-1000837*"
    "038422a7";
const char* kDocRawImuS =
    "%RAWIMUSA,2209,491612.254;2209,491612.253588,ea5afe00,329303960,-2512321,4410363,309705,607017,-1009773*1fb76c28";
const char* kDocRawImuX =
    "#RAWIMUXA,USB1,0,64.5,FINESTEERING,2209,491740.110,02000020,0dc5,16809;04,41,2209,491740.109817,ea57fe00,"
    "329394068,-2396829,"
    "4481425,321199,257329,-936077*cf9c035d";

std::uint32_t crc_of_ascii(const std::string& line) {
  const auto star = line.rfind('*');
  return novatel_crc32(line.data() + 1, star - 1);
}

std::string error_of(const std::filesystem::path& p, const ReadOptions& o = {}) {
  return testsupport::read_error(p, o);
}

TEST(NovatelCrc, MatchesNovatelsPublishedRecords) {
  EXPECT_EQ(crc_of_ascii(kDocRawImuSx), 0x038422a7u);
  EXPECT_EQ(crc_of_ascii(kDocRawImuS), 0x1fb76c28u);
  EXPECT_EQ(crc_of_ascii(kDocRawImuX), 0xcf9c035du);
  // The check value of this CRC variant (reflected 0xEDB88320, init 0, no final XOR) on "123456789".
  EXPECT_EQ(novatel_crc32("123456789", 9), 0x2DFD2D88u);
}

TEST(NovatelScale, TableEntriesAreNovatelsFactors) {
  // Hand-typed from "Table: Raw IMU Scale Factors", not from novatel.cpp.
  EXPECT_DOUBLE_EQ(novatel_imu(32).gyro_rad_per_lsb, std::pow(2.0, -21) * M_PI / 180.0);  // STIM300: 2^-21 deg
  EXPECT_DOUBLE_EQ(novatel_imu(32).accel_mps_per_lsb, std::pow(2.0, -22));                // 2^-22 m/s
  EXPECT_DOUBLE_EQ(novatel_imu(11).accel_mps_per_lsb, std::pow(2.0, -27) * 0.3048);       // HG1700-AG58: 2^-27 ft/s
  EXPECT_DOUBLE_EQ(novatel_imu(8).gyro_rad_per_lsb, std::pow(2.0, -19));                  // LN-200: 2^-19 rad
  EXPECT_DOUBLE_EQ(novatel_imu(26).accel_mps_per_lsb, 2.0e-8);                            // ISA-100C: 2.0e-8 m/s
  EXPECT_DOUBLE_EQ(novatel_imu(31).gyro_rad_per_lsb,
                   720.0 / std::pow(2.0, 31) * M_PI / 180);                       // ADIS16488: 720/2^31 deg
  EXPECT_DOUBLE_EQ(novatel_imu(33).accel_mps_per_lsb, 0.05 / std::pow(2.0, 15));  // KVH1750: 0.05/2^15 m/s
  EXPECT_EQ(parse_novatel_imu("epson-g320").code, 41);
  EXPECT_EQ(parse_novatel_imu("32").word, std::string("stim300"));
  EXPECT_THROW(parse_novatel_imu("hg9999"), InputError);
  EXPECT_THROW(novatel_imu(200), InputError);
}

TEST(NovatelReader, DecodesNovatelsExampleRecord) {
  const auto dir = testsupport::temp_dir("novatel_doc");
  write_text(dir / "doc.asc", std::string(kDocRawImuSx) + "\r\n");
  const ReadResult r = read_imu_log_lenient(dir / "doc.asc", {});
  EXPECT_EQ(r.format, LogFormat::kNovatel);
  ASSERT_EQ(r.log.size(), 1u);
  EXPECT_EQ(r.log.time_base, TimeBase::kGps);
  EXPECT_EQ(r.log.t_ns[0], (2209LL * 604800 + 491674) * 1'000'000'000LL + 13'699'000);
  EXPECT_EQ(r.log.gyro_signal, Signal::kIncrement);
  // Epson G320 at 125 Hz: 0.2 mG per 2^16 counts of rate, so an increment of counts·(0.2/2^16)·g0·1e-3/125.
  const double accel_lsb = 0.2 / 65536.0 * 9.80665e-3 / 125.0, gyro_lsb = 0.008 / 65536.0 * M_PI / 180.0 / 125.0;
  EXPECT_DOUBLE_EQ(r.log[Channel::kAz][0], 329308016 * accel_lsb);  // field "Z accel": z
  EXPECT_DOUBLE_EQ(r.log[Channel::kAy][0], 2706935 * accel_lsb);    // field "-(Y accel)": −(−2706935)
  EXPECT_DOUBLE_EQ(r.log[Channel::kAx][0], 4508389 * accel_lsb);
  EXPECT_DOUBLE_EQ(r.log[Channel::kGz][0], 196192 * gyro_lsb);
  EXPECT_DOUBLE_EQ(r.log[Channel::kGy][0], -417138 * gyro_lsb);
  EXPECT_DOUBLE_EQ(r.log[Channel::kGx][0], -1000837 * gyro_lsb);
  // The rate at 125 Hz is about g along the IMU's z: the example unit sat level, z up.
  EXPECT_NEAR(r.log[Channel::kAz][0] * 125.0, 9.855, 0.001);
  ASSERT_EQ(r.log.imu_status.size(), 1u);
  EXPECT_EQ(r.log.imu_status[0], 0xea59fe00u);
  EXPECT_EQ(r.log.imu_error[0], 0);  // IMU Info 04: bit 0 clear
  EXPECT_THAT(r.log.device, HasSubstr("epson-g320"));
  std::filesystem::remove_all(dir);
}

TEST(NovatelReader, RawImuSNeedsTheImuType) {
  const auto dir = testsupport::temp_dir("novatel_s");
  write_text(dir / "s.asc", std::string(kDocRawImuS) + "\n");
  EXPECT_THAT(error_of(dir / "s.asc"), HasSubstr("--imu-type"));
  ReadOptions o;
  o.novatel_imu = 41;
  const ImuLog log = read_imu_log(dir / "s.asc", o);
  EXPECT_DOUBLE_EQ(log[Channel::kAz][0], 329303960 * (0.2 / 65536.0 * 9.80665e-3 / 125.0));
  // RAWIMUX says Epson G320; a different --imu-type is a contradiction, not a silent rescale.
  write_text(dir / "x.asc", std::string(kDocRawImuX) + "\n");
  o.novatel_imu = 32;
  EXPECT_THAT(error_of(dir / "x.asc", o), HasSubstr("epson-g320"));
  std::filesystem::remove_all(dir);
}

SimulationConfig quiet_static(double seconds, double rate_hz) {
  SimulationConfig c;
  c.rate_hz = rate_hz;
  c.site = {units::deg_to_rad(47.4), units::deg_to_rad(8.5), 440.0};
  c.seed = 3;
  c.motion.segments.push_back({MotionSegment::Kind::kHold, seconds});
  c.gyro_noise.white = 1e-4;  // [rad/s/√Hz]: enough to exercise the counts
  c.accel_noise.white = 1e-3;
  return c;
}

class NovatelRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(NovatelRoundTrip, SamplesComeBackToTheQuantum) {
  const auto dir = testsupport::temp_dir("novatel_rt");
  const ImuLog sim = simulate(quiet_static(20.0, 125.0)).log;
  WriteOptions w;
  w.novatel_ascii = GetParam();
  w.novatel_imu = 32;
  w.novatel_site = Geodetic{units::deg_to_rad(47.4), units::deg_to_rad(8.5), 440.0};
  w.novatel_undulation_m = 48.3;
  write_imu_log(sim, dir / "imu.gps", LogFormat::kNovatel, w);
  const ReadResult r = read_imu_log_lenient(dir / "imu.gps", {});
  EXPECT_TRUE(r.anomalies.empty());
  ASSERT_EQ(r.log.size(), sim.size());
  EXPECT_EQ(r.log.t_ns.front(), w.novatel_start_gps_ns);
  const NovatelImu& stim = novatel_imu(32);
  for (std::size_t k = 0; k < sim.size(); k += 97) {
    EXPECT_EQ(r.log.t_ns[k] - r.log.t_ns[0], sim.t_ns[k] - sim.t_ns[0]);
    const double dt = 1.0 / 125.0;
    for (int c = 0; c < 3; ++c) {
      // The writer carries its rounding residue: the running sum stays within one count.
      EXPECT_NEAR(r.log.channel[c][k], sim.channel[c][k] * dt, 1.01 * stim.gyro_rad_per_lsb) << c;
      EXPECT_NEAR(r.log.channel[3 + c][k], sim.channel[3 + c][k] * dt, 1.01 * stim.accel_mps_per_lsb) << c;
    }
  }
  // The BESTPOS records of the same file give the site back: height = hgt + undulation.
  const SiteFix fix = read_site_fix(dir / "imu.gps");
  EXPECT_EQ(fix.kind, "BESTPOS");
  EXPECT_EQ(fix.fixes, 20u);
  EXPECT_NEAR(fix.position.lat_rad, units::deg_to_rad(47.4), 1e-11);
  EXPECT_NEAR(fix.position.h_m, 440.0, 1e-3);
  ASSERT_TRUE(fix.first_gps);
  EXPECT_EQ(fix.first_gps->week, 2300);
  std::filesystem::remove_all(dir);
}
INSTANTIATE_TEST_SUITE_P(AsciiAndBinary, NovatelRoundTrip, ::testing::Values(false, true));

TEST(NovatelReader, BrokenFilesNameTheRecord) {
  const auto dir = testsupport::temp_dir("novatel_bad");
  const ImuLog sim = simulate(quiet_static(2.0, 125.0)).log;
  WriteOptions w;
  w.novatel_ascii = true;
  write_imu_log(sim, dir / "a.asc", LogFormat::kNovatel, w);
  std::string text;
  {
    std::ifstream in(dir / "a.asc", std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  // One digit changed on line 10: its CRC no longer matches.
  std::size_t pos = 0;
  for (int l = 1; l < 10; ++l) pos = text.find('\n', pos) + 1;
  std::string bad = text;
  const std::size_t comma = bad.find(",-", pos + 40);
  bad[comma + 2] = bad[comma + 2] == '1' ? '2' : '1';
  write_text(dir / "crc.asc", bad);
  EXPECT_THAT(error_of(dir / "crc.asc"), HasSubstr("crc.asc:10:"));
  EXPECT_THAT(error_of(dir / "crc.asc"), HasSubstr("bad CRC"));
  const ReadResult lenient = read_imu_log_lenient(dir / "crc.asc", {});
  ASSERT_EQ(lenient.anomalies.size(), 1u);
  EXPECT_EQ(lenient.anomalies[0].kind, LogAnomaly::Kind::kBadChecksum);
  EXPECT_EQ(lenient.log.size(), sim.size() - 1);
  const InspectReport report = inspect(lenient.log, lenient.anomalies, {});
  EXPECT_EQ(report.bad_checksum, 1u);
  EXPECT_EQ(report.time_not_increasing + report.time_duplicated, 0u);
  EXPECT_TRUE(report.has_failures());
  // A line cut in the middle.
  write_text(dir / "cut.asc", text.substr(0, pos + 30));
  EXPECT_THAT(error_of(dir / "cut.asc"), HasSubstr("cut.asc:10:"));
  // Binary: truncated, and a flipped byte.
  w.novatel_ascii = false;
  write_imu_log(sim, dir / "b.gps", LogFormat::kNovatel, w);
  std::string bin;
  {
    std::ifstream in(dir / "b.gps", std::ios::binary);
    bin.assign(std::istreambuf_iterator<char>(in), {});
  }
  write_text(dir / "trunc.gps", bin.substr(0, bin.size() - 7));
  EXPECT_THAT(error_of(dir / "trunc.gps"), HasSubstr("truncated NovAtel binary record"));
  std::string flipped = bin;
  flipped[56 * 4 + 30] ^= 0x10;  // inside the fifth record's increments
  write_text(dir / "flip.gps", flipped);
  EXPECT_THAT(error_of(dir / "flip.gps"), HasSubstr("flip.gps:5:"));
  // Garbage between records is skipped and counted (issue 24), as NovAtel's decoder skips it.
  write_text(dir / "junk.gps", bin.substr(0, 56 * 3) + "hello" + bin.substr(56 * 3));
  const ImuLog junk = read_imu_log(dir / "junk.gps", {});
  EXPECT_EQ(junk.size(), sim.size());
  ASSERT_EQ(junk.notes.size(), 1u);
  EXPECT_THAT(junk.notes[0], HasSubstr("5 bytes between records skipped, the first at byte 168"));
  std::filesystem::remove_all(dir);
}

TEST(NovatelReader, WindowInGpsSecondsOfWeek) {
  const auto dir = testsupport::temp_dir("novatel_gps");
  const ImuLog sim = simulate(quiet_static(10.0, 100.0)).log;
  WriteOptions w;
  // Two seconds before the end of GPS week 2300: the log runs into week 2301.
  w.novatel_start_gps_ns = (2301LL * 604800 - 2) * 1'000'000'000LL;
  write_imu_log(sim, dir / "imu.gps", LogFormat::kNovatel, w);
  ReadOptions o;
  o.start_gps_s = 3.0;  // seconds into week 2301
  o.end_gps_s = 5.0;
  const ImuLog log = read_imu_log(dir / "imu.gps", o);
  EXPECT_EQ(gps_week_time(log.t_ns.front()).week, 2301);
  EXPECT_NEAR(gps_week_time(log.t_ns.front()).seconds, 3.0, 1e-9);
  EXPECT_NEAR(static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9, 2.0, 1e-9);
  o.start_s = 1.0;
  EXPECT_THAT(error_of(dir / "imu.gps", o), HasSubstr("not both"));
  std::filesystem::remove_all(dir);
}

std::string novatel_ascii(const std::string& body) {
  char crc[16];
  std::snprintf(crc, sizeof crc, "*%08x\r\n", novatel_crc32(body.data(), body.size()));
  return "#" + body + crc;
}

TEST(SiteSource, InspvaxWhenThereIsNoBestpos) {
  const auto dir = testsupport::temp_dir("inspvax");
  const std::string head = "INSPVAXA,COM1,0,73.5,FINESTEERING,2300,3600.000,02000000,0000,16809;";
  std::string text = novatel_ascii(head + "INS_ALIGNING,NONE,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,00000000,0");
  for (int k = 0; k < 3; ++k)
    text += novatel_ascii(head +
                          "INS_SOLUTION_GOOD,INS_PSRSP,51.11637873403,-114.03825114994,1063.6093,-16.9000,0.0,0.0,0.0,"
                          "0.1,0.2,191.2,0.9,0.8,1.5,0.01,0.01,0.01,0.02,0.02,0.05,00000000,0");
  write_text(dir / "ins.asc", text);
  const SiteFix fix = read_site_fix(dir / "ins.asc");
  EXPECT_EQ(fix.kind, "INSPVAX");
  EXPECT_EQ(fix.fixes, 3u);
  EXPECT_EQ(fix.without_solution, 1u);  // still aligning: no position yet
  EXPECT_NEAR(units::rad_to_deg(fix.position.lat_rad), 51.11637873403, 1e-12);
  EXPECT_NEAR(fix.position.h_m, 1063.6093 - 16.9, 1e-9);  // above the geoid + undulation
  std::filesystem::remove_all(dir);
}

std::string gga(const std::string& fields) {
  std::uint8_t x = 0;
  for (const char c : fields) x ^= static_cast<std::uint8_t>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", x);
  return "$" + fields + tail;
}

TEST(SiteSource, GgaGivesEllipsoidalHeightFromAltitudeAndSeparation) {
  const auto dir = testsupport::temp_dir("gga");
  // 47°24.0000' N, 8°30.6000' E, 392.1 m above the geoid, geoid 48.3 m above the ellipsoid.
  std::string text;
  for (int k = 0; k < 5; ++k)
    text += gga("GNGGA,1200" + std::to_string(10 + k) + ".00,4724.0000,N,00830.6000,E,1,12,0.8,392.1,M,48.3,M,,");
  text += gga("GPGGA,120020.00,,,,,0,00,99.0,,M,,M,,");  // no fix: skipped
  write_text(dir / "site.nmea", text);
  const SiteFix fix = read_site_fix(dir / "site.nmea");
  EXPECT_EQ(fix.kind, "GGA");
  EXPECT_EQ(fix.fixes, 5u);
  EXPECT_EQ(fix.without_solution, 1u);
  EXPECT_NEAR(units::rad_to_deg(fix.position.lat_rad), 47.4, 1e-12);
  EXPECT_NEAR(units::rad_to_deg(fix.position.lon_rad), 8.51, 1e-12);
  EXPECT_NEAR(fix.position.h_m, 440.4, 1e-9);
  // A wrong checksum, a missing separation and a wandering receiver are refused.
  std::string bad = gga("GNGGA,120010.00,4724.0000,N,00830.6000,E,1,12,0.8,392.1,M,48.3,M,,");
  bad[bad.size() - 3] = bad[bad.size() - 3] == '0' ? '1' : '0';
  write_text(dir / "bad.nmea", bad);
  EXPECT_THROW(read_site_fix(dir / "bad.nmea"), InputError);
  write_text(dir / "nosep.nmea", gga("GNGGA,120010.00,4724.0000,N,00830.6000,E,1,12,0.8,392.1,M,,M,,"));
  try {
    read_site_fix(dir / "nosep.nmea");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("geoid separation"));
    // What works: the site on the command line (--height alone needs --lat), with this fix's place.
    EXPECT_THAT(e.what(), HasSubstr("nosep.nmea:1:"));
    EXPECT_THAT(e.what(), HasSubstr("--lat 47.40000000 --lon 8.51000000 --height H instead of --site-from"));
    EXPECT_THAT(e.what(), HasSubstr("altitude 392.100 m + the geoid separation"));
  }
  write_text(dir / "moving.nmea", gga("GNGGA,120010.00,4724.0000,N,00830.6000,E,1,12,0.8,392.1,M,48.3,M,,") +
                                      gga("GNGGA,120011.00,4724.1000,N,00830.6000,E,1,12,0.8,392.1,M,48.3,M,,"));
  EXPECT_THROW(read_site_fix(dir / "moving.nmea"), InputError);
  write_text(dir / "none.txt", "$GPRMC,120010.00,A,4724.0000,N,00830.6000,E,0.0,0.0,161226,,,A*00\n");
  EXPECT_THROW(read_site_fix(dir / "none.txt"), InputError);
  std::filesystem::remove_all(dir);
}

// A terminal capture (issue 24): the receiver's replies to commands (<OK), its [COM1] prompts
// and another protocol's bytes lie between the records. They are skipped and counted, the
// samples are those of the clean log, and an ASCII record keeps its line number.
TEST(NovatelReader, BytesBetweenRecordsAreSkippedAndCounted) {
  const auto dir = testsupport::temp_dir("novatel_capture");
  const ImuLog sim = simulate(quiet_static(1.0, 125.0)).log;
  WriteOptions w;
  w.novatel_ascii = true;
  write_imu_log(sim, dir / "clean.asc", LogFormat::kNovatel, w);
  std::string clean;
  {
    std::ifstream in(dir / "clean.asc", std::ios::binary);
    clean.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t cut = clean.find('\n', clean.size() / 2) + 1;             // after a whole line
  const std::string head = "\r\n<OK\r\n[COM1]";                               // a blank line, then 11 bytes
  const std::string reply = "log rawimusxa onnew\r\n<OK\r\n[COM1]";           // 32 bytes
  const std::string ubx = std::string("\xB5\x62\x01\x07\x5C\x00", 6) + "$>";  // 8 bytes, no record
  write_text(dir / "capture.txt", head + clean.substr(0, cut) + reply + ubx + "\r\n" + clean.substr(cut));
  const ReadResult r = read_imu_log_lenient(dir / "capture.txt", {});  // the format is guessed from it
  EXPECT_EQ(r.format, LogFormat::kNovatel);
  EXPECT_TRUE(r.anomalies.empty());
  const ImuLog expected = read_imu_log(dir / "clean.asc", {});
  ASSERT_EQ(r.log.size(), expected.size());
  EXPECT_EQ(r.log.t_ns, expected.t_ns);
  EXPECT_EQ(r.log[Channel::kAz], expected[Channel::kAz]);
  EXPECT_EQ(r.log[Channel::kGx], expected[Channel::kGx]);
  ASSERT_EQ(r.log.notes.size(), 1u);
  // The blank first line is a line end between records, not counted; the rest is, up to the next
  // record: 11, then 32 + 8 + the "\r\n" after the UBX bytes.
  EXPECT_THAT(r.log.notes[0],
              HasSubstr(std::to_string(11 + 32 + 8 + 2) + " bytes between records skipped, the first at byte 2"));
  // A bad CRC after the skipped lines is named at its line in the capture: the first record is on
  // line 3 (after "" and "<OK"), the first after the reply on the fourth line after the last
  // record before it ("log ...", "<OK", "[COM1]" and the UBX bytes, then the record).
  const long lines_before_cut =
      static_cast<long>(std::count(clean.begin(), clean.begin() + static_cast<long>(cut), '\n'));
  std::string bad = head + clean.substr(0, cut) + reply + ubx + "\r\n" + clean.substr(cut);
  const std::size_t at = (head + clean.substr(0, cut) + reply + ubx + "\r\n").size();
  const std::size_t digit = bad.find(",-", at + 40) + 2;
  bad[digit] = bad[digit] == '1' ? '2' : '1';
  write_text(dir / "bad.txt", bad);
  EXPECT_THAT(error_of(dir / "bad.txt", {}), HasSubstr("bad.txt:" + std::to_string(2 + lines_before_cut + 4) + ":"));
  // A file with no record at all is still refused, naming the file.
  write_text(dir / "replies.txt", "\r\n<OK\r\n[COM1]<OK\r\n[COM1]");
  ReadOptions novatel;
  novatel.format = LogFormat::kNovatel;
  EXPECT_THAT(error_of(dir / "replies.txt", novatel), HasSubstr("replies.txt: no NovAtel record at all"));
  // A truncated record is refused, skipped bytes or not.
  write_text(dir / "cut.txt", head + clean.substr(0, cut + 40));
  EXPECT_THAT(error_of(dir / "cut.txt", {}), HasSubstr("cut.txt:" + std::to_string(2 + lines_before_cut + 1) + ":"));
  std::filesystem::remove_all(dir);
}

// An IMU Type outside the table is named with its file, record and byte (issue 24).
TEST(NovatelReader, AnUnknownImuTypeNamesTheFileAndTheRecord) {
  const auto dir = testsupport::temp_dir("novatel_type");
  const std::string body =
      "RAWIMUSXA,2209,491674.014;04,99,2209,491674.013699,ea59fe00,329308016,-2706935,4508389,196192,417138,-1000837";
  char crc[16];
  std::snprintf(crc, sizeof crc, "*%08x\r\n", novatel_crc32(body.data(), body.size()));
  write_text(dir / "t.asc", std::string(kDocRawImuSx) + "\r\n%" + body + crc);
  const std::string e = error_of(dir / "t.asc");
  EXPECT_THAT(e, HasSubstr((dir / "t.asc").string() + ":2:"));
  EXPECT_THAT(e, HasSubstr("RAWIMUSX record at byte " + std::to_string(std::string(kDocRawImuSx).size() + 2)));
  EXPECT_THAT(e, HasSubstr("NovAtel IMU type 99 has no scale factors"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb

// PSINS "SIMU" text (data/align/README.md): '%' comments, three header lines
// (attitude/velocity placeholders; lat lon h t0 ts[ms] g; gf[arcsec/count]×3 af[µg·s/count]×3),
// then six integer increments gx gy gz ax ay az per line; sample k (1-based) at t0 + k·ts.
#include <cmath>
#include <inswb/devices/error.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

#include "text_readers.hpp"
#include "text_scan.hpp"

namespace inswb::detail {
namespace {

std::array<double, 6> header_numbers(const std::filesystem::path& path, const Line& line, const char* what) {
  std::vector<FieldRef> f;
  split_whitespace(line.text, f);
  if (f.size() != 6)
    fail(path, line.number, 0,
         std::string("PSINS header (") + what + "): expected 6 numbers, found " + std::to_string(f.size()));
  std::array<double, 6> v{};
  for (int i = 0; i < 6; ++i) {
    if (!parse_double(f[i].text, v[i]))
      fail(path, line.number, f[i].column,
           std::string("PSINS header (") + what + "): '" + quote(f[i].text) + "' is not a number");
  }
  return v;
}

}  // namespace

void read_psins(const std::filesystem::path& path, std::string_view data, const ReadOptions& options, ReadResult& out) {
  if (options.gyro_unit || options.accel_unit)
    fail(path, 0, 0, "PSINS files carry their own scale factors: drop --gyro-unit/--accel-unit");
  if (options.rate_hz) fail(path, 0, 0, "PSINS files carry their own sampling interval: drop --rate");
  LineReader reader(data, path);
  Line line;
  const char* kHeaders[3] = {"pitch roll yaw VE VN VU", "lat lon h t0 ts g", "gf af scale factors"};
  std::array<double, 6> header[3];
  for (int h = 0; h < 3; ++h) {
    bool found = false;
    while (reader.next(line)) {
      if (!is_blank_or_comment(line.text, "%")) {
        found = true;
        break;
      }
    }
    if (!found) fail(path, line.number, 0, std::string("PSINS header line missing: ") + kHeaders[h]);
    header[h] = header_numbers(path, line, kHeaders[h]);
  }
  const auto& pos = header[1];
  const double ts_ms = pos[4], g = pos[5];
  if (!(ts_ms > 0.0)) fail(path, 0, 0, "PSINS header: sampling interval ts must be positive");
  if (!(g > 9.0 && g < 10.5)) fail(path, 0, 0, "PSINS header: g = " + std::to_string(g) + " m/s^2 is implausible");
  out.log.site = Geodetic{units::deg_to_rad(pos[0]), units::deg_to_rad(pos[1]), pos[2]};
  validate_site(*out.log.site, (path.string() + ": PSINS header site").c_str());
  if (!(ts_ms < 1e4) || !std::isfinite(pos[3]) || !(std::abs(pos[3]) < 9e9))
    fail(path, 0, 0, "PSINS header: t0 or ts out of range (t0 in seconds, ts in milliseconds)");
  std::array<double, kChannelCount> factor{};
  for (int a = 0; a < 3; ++a) {
    factor[a] = header[2][a] * units::kArcsecToRad;
    factor[3 + a] = header[2][3 + a] * 1e-6 * g;
  }
  const auto t0_ns = static_cast<std::int64_t>(std::llround(pos[3] * 1e9));
  std::array<bool, kChannelCount> present;
  present.fill(true);
  LogBuilder builder(out, present, data.size() / 16);
  std::vector<FieldRef> fields;
  double values[kChannelCount] = {};
  long columns[kChannelCount] = {};
  std::int64_t k = 0;
  while (reader.next(line)) {
    if (is_blank_or_comment(line.text, "%")) continue;
    split_whitespace(line.text, fields);
    if (fields.size() != 6)
      fail(path, line.number, 0,
           "expected 6 integer increments, found " + std::to_string(fields.size()) + " columns" +
               (fields.size() < 6 ? " (truncated line?)" : ""));
    for (int c = 0; c < kChannelCount; ++c) {
      long long count = 0;
      if (!parse_integer(fields[c].text, count))
        fail(path, line.number, fields[c].column, "'" + std::string(fields[c].text) + "' is not an integer count");
      values[c] = static_cast<double>(count);
      columns[c] = fields[c].column;
    }
    ++k;
    builder.add(line.number, t0_ns + static_cast<std::int64_t>(std::llround(static_cast<double>(k) * ts_ms * 1e6)), 0,
                values, columns);
  }
  finish_log(out, options, factor, Signal::kIncrement, Signal::kIncrement);
}

}  // namespace inswb::detail

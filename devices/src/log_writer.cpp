// Writers of every readable format (docs/formats.md). Each goes through AtomicFile.
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/units.hpp>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "binary_log.hpp"

namespace inswb {
namespace {

void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, r.ptr);
}

void append_time(std::string& out, std::int64_t t_ns) {
  if (t_ns < 0) {
    out += '-';
    t_ns = -t_ns;
  }
  out += std::to_string(t_ns / 1'000'000'000LL);
  std::string frac = std::to_string(t_ns % 1'000'000'000LL);
  out += '.';
  out.append(9 - frac.size(), '0');
  out += frac;
}

const char* unit_word(Signal s, bool gyro) {
  switch (s) {
    case Signal::kRate: return gyro ? "rad/s" : "m/s^2";
    case Signal::kIncrement: return gyro ? "rad" : "m/s";
    case Signal::kCounts: return "counts";
  }
  return "";
}

std::vector<int> present_channels(const ImuLog& log) {
  std::vector<int> c;
  for (int i = 0; i < kChannelCount; ++i) {
    if (log.has(static_cast<Channel>(i))) c.push_back(i);
  }
  return c;
}

void flush_if_large(std::string& buf, std::ofstream& out) {
  if (buf.size() < (1u << 20)) return;
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  buf.clear();
}

void write_text(const ImuLog& log, std::ofstream& out, char sep, bool header) {
  const auto chans = present_channels(log);
  std::string buf;
  if (header) {
    buf += "# written by inswb; gyro " + std::string(signal_name(log.gyro_signal)) + ", accel " +
           signal_name(log.accel_signal) + "\nt[s]";
    for (int c : chans) {
      buf += std::string(",") + channel_name(static_cast<Channel>(c)) + "[" +
             unit_word(c < 3 ? log.gyro_signal : log.accel_signal, c < 3) + "]";
    }
    buf += '\n';
  }
  for (std::size_t k = 0; k < log.size(); ++k) {
    if ((k & 0xFFFF) == 0) throw_if_cancelled();
    append_time(buf, log.t_ns[k]);
    for (int c : chans) {
      buf += sep;
      append_double(buf, log.channel[c][k]);
    }
    buf += '\n';
    flush_if_large(buf, out);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

// KF-GINS and PSINS hold increments: rates times their interval (first: the median interval).
ImuLog as_increments(const ImuLog& log, const char* format) {
  if (!log.has_gyro() || !log.has_accel())
    throw std::invalid_argument(std::string(format) + " needs all six channels");
  if (log.gyro_signal == Signal::kCounts || log.accel_signal == Signal::kCounts)
    throw std::invalid_argument(std::string(format) + " cannot hold raw counts");
  ImuLog out = log;
  const double dt0 = median_dt_s(log);
  for (int c = 0; c < kChannelCount; ++c) {
    if ((c < 3 ? log.gyro_signal : log.accel_signal) != Signal::kRate) continue;
    auto& v = out.channel[c];
    v[0] *= dt0;
    for (std::size_t k = 1; k < v.size(); ++k) v[k] *= static_cast<double>(log.t_ns[k] - log.t_ns[k - 1]) * 1e-9;
  }
  out.gyro_signal = out.accel_signal = Signal::kIncrement;
  return out;
}

void write_kfgins(const ImuLog& log, std::ofstream& out) { write_text(as_increments(log, "KF-GINS"), out, ' ', false); }

void write_psins(const ImuLog& in, std::ofstream& out, const WriteOptions& o) {
  const ImuLog log = as_increments(in, "PSINS");
  const std::int64_t dt_ns = log.size() >= 2 ? log.t_ns[1] - log.t_ns[0] : 0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    if (std::llabs((log.t_ns[k] - log.t_ns[k - 1]) - dt_ns) > 1)
      throw std::invalid_argument("PSINS needs a constant sampling interval");
  }
  const double ts_ms = static_cast<double>(dt_ns) * 1e-6;
  std::string buf = "% PSINS-format SIMU log written by inswb\n\n0 0 0 0 0 0\n";
  char line[256];
  std::snprintf(line, sizeof line, "%.8f %.8f %.3f %.9f %.9f %.6f\n", units::rad_to_deg(o.psins_site.lat_rad),
                units::rad_to_deg(o.psins_site.lon_rad), o.psins_site.h_m,
                static_cast<double>(log.t_ns.front() - dt_ns) * 1e-9, ts_ms, o.psins_g_mps2);
  buf += line;
  std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g %.9g %.9g\n", o.psins_gyro_arcsec_per_count,
                o.psins_gyro_arcsec_per_count, o.psins_gyro_arcsec_per_count, o.psins_accel_ug_s_per_count,
                o.psins_accel_ug_s_per_count, o.psins_accel_ug_s_per_count);
  buf += line;
  const double step[2] = {o.psins_gyro_arcsec_per_count * units::kArcsecToRad,
                          o.psins_accel_ug_s_per_count * 1e-6 * o.psins_g_mps2};
  double residue[kChannelCount] = {};
  for (std::size_t k = 0; k < log.size(); ++k) {
    if ((k & 0xFFFF) == 0) throw_if_cancelled();
    for (int c = 0; c < kChannelCount; ++c) {
      residue[c] += log.channel[c][k] / step[c / 3];   // carry the quantization residue
      const double count = std::nearbyint(residue[c]);
      residue[c] -= count;
      if (c) buf += ' ';
      buf += std::to_string(static_cast<long long>(count));
    }
    buf += '\n';
    flush_if_large(buf, out);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void write_binary(const ImuLog& log, std::ofstream& out) {
  detail::BinaryHeader h{};
  std::copy(std::begin(detail::kBinaryMagic), std::end(detail::kBinaryMagic), h.magic);
  h.version = detail::kBinaryVersion;
  for (int c : present_channels(log)) h.channel_mask |= 1u << c;
  h.gyro_signal = static_cast<std::uint8_t>(log.gyro_signal);
  h.accel_signal = static_cast<std::uint8_t>(log.accel_signal);
  h.sample_count = log.size();
  h.nominal_rate_hz = log.size() >= 2 ? 1.0 / median_dt_s(log) : 0.0;
  out.write(reinterpret_cast<const char*>(&h), sizeof h);
  out.write(reinterpret_cast<const char*>(log.t_ns.data()), static_cast<std::streamsize>(8 * log.size()));
  for (int c : present_channels(log))
    out.write(reinterpret_cast<const char*>(log.channel[c].data()), static_cast<std::streamsize>(8 * log.size()));
}

}  // namespace

void write_imu_log(const ImuLog& log, const std::filesystem::path& path, LogFormat format,
                   const WriteOptions& options) {
  if (present_channels(log).empty()) throw std::invalid_argument("write_imu_log: the log has no channels");
  AtomicFile file(path, format == LogFormat::kBinary);
  switch (format) {
    case LogFormat::kCsv: write_text(log, file.stream(), ',', true); break;
    case LogFormat::kColumns: write_text(log, file.stream(), ' ', false); break;
    case LogFormat::kKfGins: write_kfgins(log, file.stream()); break;
    case LogFormat::kPsins: write_psins(log, file.stream(), options); break;
    case LogFormat::kBinary: write_binary(log, file.stream()); break;
  }
  file.commit();
}

}  // namespace inswb

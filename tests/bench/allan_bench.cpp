// The Allan speed benchmark of docs/allan.md (DESIGN "Speed"); not part of ctest. One process per
// measurement so that each peak RSS is its own:
//   inswb_bench generate FILE [HOURS]  a six-axis IMU500 log at 600 Hz (24 h unless HOURS), CSV
//                                when FILE ends in .csv, else the binary layout
//   inswb_bench allan FILE       inswb's path (memory-mapped, 2 threads), full characterization
//   inswb_bench plain FILE       a plain single-threaded prefix-sum OADEV on the same tau grid
//   inswb_bench csv FILE         CSV reader throughput (FILE is written first if absent)
//   inswb_bench sha FILE         SHA-256 of the input, as every result's provenance needs
#include <glog/logging.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <inswb/app/json_io.hpp>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <string>

namespace {
using namespace inswb;

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / (1024.0 * 1024.0);
}

SimulationConfig imu500(double duration_s, double rate_hz) {
  SimulationConfig c;
  c.rate_hz = rate_hz;
  c.duration_s = duration_s;
  c.site = {units::deg_to_rad(23.03), units::deg_to_rad(120.22), 30.0};
  c.seed = 2026;
  c.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.007);
  c.gyro_noise.bias_instability = units::deg_h_to_rad_s(0.3);
  c.gyro_noise.flicker_tau_max_s = 1e5;
  c.accel_noise.white = units::mps_rth_to_mps2_rthz(0.0288);
  c.accel_noise.bias_instability = units::ug_to_mps2(20.0);
  c.accel_noise.flicker_tau_max_s = 1e5;
  return c;
}

int generate(const char* file, double hours) {
  const double t0 = now_s();
  const auto sim = simulate(imu500(hours * 3600.0, 600.0));
  const bool csv = std::filesystem::path(file).extension() == ".csv";
  write_imu_log(sim.log, file, csv ? LogFormat::kCsv : LogFormat::kBinary);
  std::printf("generate: %zu samples x 6 axes in %.1f s -> %s (%.2f GB)\n", sim.log.size(), now_s() - t0, file,
              static_cast<double>(std::filesystem::file_size(file)) / 1e9);
  return 0;
}

int allan(const char* file) {
  const double t0 = now_s();
  const MappedBinaryLog log(file);
  calib::AllanOptions o;
  o.threads = 2;
  const auto r = calib::characterize_noise(log.view(), o, file);
  const double t = now_s() - t0;
  const double data_gb = static_cast<double>(std::filesystem::file_size(file)) / (1024.0 * 1024.0 * 1024.0);
  std::printf(
      "allan: %zu axes x %zu taus (%.1f per decade) in %.2f s; peak RSS %.2f GiB = %.2f x the float64 data (%.2f "
      "GiB)\n",
      r.axes.size(), r.axes[0].points.size(), 10.0, t, peak_rss_gb(), peak_rss_gb() / data_gb, data_gb);
  const auto& g = r.axes[0].fit.terms;
  std::printf("allan: gyro_x ARW %.5f deg/rt-h, BI %.4f deg/h (truth 0.007, 0.3)\n",
              units::rad_s_rthz_to_deg_rth(g[calib::kWhite].value),
              units::rad_s_to_deg_h(g[calib::kBiasInstability].value));
  return 0;
}

// The baseline: the textbook implementation, one thread, the log read into vectors, the phase
// in long double, one pass per tau.
int plain(const char* file) {
  const double t0 = now_s();
  const ImuLog log = read_imu_log(file, {});
  const double tau0 = median_dt_s(log);
  const auto ms = calib::averaging_factors(log.size() + 1, calib::Statistic::kOadev, {});
  double check = 0.0;
  for (int c = 0; c < kChannelCount; ++c) {
    const auto& y = log.channel[c];
    long double mean = 0.0L;
    for (double v : y) mean += v;
    mean /= static_cast<long double>(y.size());
    std::vector<double> x(y.size() + 1, 0.0);
    long double acc = 0.0L;
    for (std::size_t k = 0; k < y.size(); ++k) x[k + 1] = static_cast<double>(acc += (y[k] - mean) * tau0);
    for (std::size_t m : ms) {
      double s = 0.0;
      for (std::size_t k = 0; k + 2 * m < x.size(); ++k) {
        const double d = x[k + 2 * m] - 2.0 * x[k + m] + x[k];
        s += d * d;
      }
      check += std::sqrt(s / (2.0 * m * m * tau0 * tau0 * static_cast<double>(x.size() - 2 * m)));
    }
  }
  std::printf(
      "plain: 6 axes x %zu taus in %.2f s (single thread, vectors, long double phase); peak RSS %.2f GiB (%.3g)\n",
      ms.size(), now_s() - t0, peak_rss_gb(), check);
  return 0;
}

int csv(const char* file) {
  if (!std::filesystem::exists(file)) write_imu_log(simulate(imu500(1800.0, 600.0)).log, file, LogFormat::kCsv);
  const double mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
  const double t0 = now_s();
  const ImuLog log = read_imu_log(file, {});
  const double t = now_s() - t0;
  std::printf("csv: %zu lines, %.1f MB in %.3f s = %.0f MB/s\n", log.size(), mb, t, mb / t);
  return 0;
}

int sha(const char* file) {
  const double t0 = now_s();
  const std::string h = app::sha256_file(file);
  const double t = now_s() - t0;
  std::printf("sha256: %.2f GB in %.2f s = %.2f GB/s (%s...)\n",
              static_cast<double>(std::filesystem::file_size(file)) / 1e9, t,
              static_cast<double>(std::filesystem::file_size(file)) / 1e9 / t, h.substr(0, 12).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging(argv[0]);
  if (argc != 3 && !(argc == 4 && std::string(argv[1]) == "generate")) {
    std::fprintf(stderr, "usage: inswb_bench generate FILE [HOURS] | allan|plain|csv|sha FILE\n");
    return 1;
  }
  const std::string what = argv[1];
  try {
    if (what == "generate") return generate(argv[2], argc == 4 ? std::stod(argv[3]) : 24.0);
    if (what == "allan") return allan(argv[2]);
    if (what == "plain") return plain(argv[2]);
    if (what == "csv") return csv(argv[2]);
    if (what == "sha") return sha(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inswb_bench: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "inswb_bench: unknown measurement %s\n", argv[1]);
  return 1;
}

#include "results.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <stdexcept>

#include "thermal_pages.hpp"

namespace inswb::report::detail {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::optional<nlohmann::json> json_if(const std::filesystem::path& p, std::vector<std::filesystem::path>& files) {
  if (!std::filesystem::exists(p)) return std::nullopt;
  if (std::filesystem::is_directory(p)) throw InputError(p.string(), 0, 0, "is a folder, not a result file");
  std::ifstream in(p);
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("schema_version", 0) != 1) throw InputError(p.string(), 0, 0, "schema_version must be 1");
    files.push_back(p);
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string(), 0, 0, std::string("not valid JSON: ") + e.what());
  }
}

std::optional<Csv> csv_if(const std::filesystem::path& p, std::vector<std::filesystem::path>& files) {
  if (!std::filesystem::exists(p)) return std::nullopt;
  files.push_back(p);
  return read_csv(p);
}

}  // namespace

bool Csv::has(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

const std::vector<double>& Csv::col(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return columns[i];
  throw std::out_of_range("no column " + name);
}

Csv read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, 0, "cannot open for reading");
  Csv c;
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    if (c.header.empty()) {
      c.header = f;
      c.columns.assign(f.size(), {});
      continue;
    }
    if (f.size() != c.header.size())
      throw InputError(path.string(), n, 0,
                       std::to_string(f.size()) + " fields where the header has " + std::to_string(c.header.size()));
    for (std::size_t i = 0; i < f.size(); ++i) {
      double v = std::nan("");
      if (!f[i].empty()) {
        const auto r = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
        if (r.ec != std::errc() || r.ptr != f[i].data() + f[i].size())
          throw InputError(path.string(), n, static_cast<long>(i + 1), "'" + f[i] + "' is not a number");
      }
      c.columns[i].push_back(v);
    }
  }
  if (c.header.empty()) throw InputError(path.string(), n, 0, "no header line");
  return c;
}

namespace {

using nlohmann::json;

constexpr std::size_t kMaxTau = 10000;       // ≥ 10 per decade over many decades; the 24 h log has ~100
constexpr std::size_t kMaxRows = 100000000;  // any array of a result file

void check_rows3(const Shape& c, const json& m, const std::string& key) {
  if (!m.is_array() || m.size() != 3) c.fail(key, "must be a 3x3 matrix");
  for (std::size_t i = 0; i < 3; ++i) {
    if (!m[i].is_array() || m[i].size() != 3) c.fail(key + "[" + std::to_string(i) + "]", "must be a row of 3 numbers");
    for (std::size_t k = 0; k < 3; ++k)
      c.is(m[i][k], key + "[" + std::to_string(i) + "][" + std::to_string(k) + "]", Shape::kNumber);
  }
}

void check_provenance(const Shape& c, const json& j) {
  const json* p = c.member(j, "", "provenance", Shape::kObject);
  if (!p) return;
  c.member(*p, "provenance", "command", Shape::kString);
  if (const json* o = c.member(*p, "provenance", "options", Shape::kObject))
    for (const char* k : {"lat_deg", "lon_deg", "height_m"}) c.member(*o, "provenance.options", k, Shape::kNumber);
  if (const json* in = c.member(*p, "provenance", "inputs", Shape::kArray)) {
    if (in->size() > 100000) c.fail("provenance.inputs", "holds " + std::to_string(in->size()) + " inputs");
    for (std::size_t i = 0; i < in->size(); ++i) {
      const std::string at = "provenance.inputs[" + std::to_string(i) + "]";
      c.is((*in)[i], at, Shape::kObject);
      c.member((*in)[i], at, "path", Shape::kString);
      c.member((*in)[i], at, "sha256", Shape::kStringOrNull);
    }
  }
}

void check_noise(const Shape& c, const json& n) {
  for (const char* k : {"sample_rate_hz", "duration_s"}) c.member(n, "", k, Shape::kNumberOrNull);
  c.member(n, "", "statistic", Shape::kString);
  const json& axes = *c.member(n, "", "axes", Shape::kObject, true);
  if (axes.size() > 64) c.fail("axes", "holds " + std::to_string(axes.size()) + " axes");
  for (const auto& [name, a] : axes.items()) {
    const std::string at = "axes." + name;
    c.is(a, at, Shape::kObject);
    const json& tau = c.array(a, at, "tau_s", Shape::kNumber, 0, kMaxTau, 1);
    for (std::size_t i = 0; i < tau.size(); ++i) {
      const double t = tau[i].get<double>();
      if (!(t > 0.0) || !std::isfinite(t))
        c.fail(at + ".tau_s[" + std::to_string(i) + "]", "must be a positive number of seconds");
      if (i > 0 && !(t > tau[i - 1].get<double>()))
        c.fail(at + ".tau_s[" + std::to_string(i) + "]", "must be larger than the τ before it");
    }
    for (const char* k : {"adev", "adev_lo", "adev_hi"}) c.array(a, at, k, Shape::kNumberOrNull, tau.size());
    const json& terms = *c.member(a, at, "terms", Shape::kObject, true);
    for (const char* t : {"white", "bias_instability", "random_walk", "quantization", "rate_ramp"}) {
      const json* term = c.member(terms, at + ".terms", t, Shape::kObject,
                                  std::string(t) != "quantization" && std::string(t) != "rate_ramp");
      if (!term) continue;
      const std::string tat = at + ".terms." + t;
      const json* id = c.member(*term, tat, "identifiable", Shape::kBool);
      const bool resolved = id && id->get<bool>();  // a resolved term has its value and bounds
      for (const char* k : {"value", "lo", "hi"})
        c.member(*term, tat, k, resolved ? Shape::kNumber : Shape::kNumberOrNull, resolved);
    }
    if (const json* r = c.member(a, at, "ieee_read_offs", Shape::kObject))
      c.member(*r, at + ".ieee_read_offs", "tau_at_minimum_s", Shape::kNumber);
  }
  if (const json* spec = c.member(n, "", "spec_check", Shape::kArray)) {
    if (spec->size() > 10000) c.fail("spec_check", "holds " + std::to_string(spec->size()) + " lines");
    for (std::size_t i = 0; i < spec->size(); ++i) {
      const std::string at = "spec_check[" + std::to_string(i) + "]";
      const json& s = (*spec)[i];
      c.is(s, at, Shape::kObject);
      for (const char* k : {"axis", "term", "verdict", "source"}) c.member(s, at, k, Shape::kString);
      for (const char* k : {"measured", "measured_lo", "measured_hi"}) c.member(s, at, k, Shape::kNumberOrNull);
      c.member(s, at, "limit", Shape::kNumber);
      for (const char* k : {"identifiable", "pass"}) c.member(s, at, k, Shape::kBool);
    }
  }
}

void check_calibration(const Shape& c, const json& j, bool gyro) {
  for (const char* k : {"model", "method", "input_unit", "solver"}) c.member(j, "", k, Shape::kString);
  c.member(j, "", "reduced_chi2", Shape::kNumberOrNull);
  if (const json* ic = c.member(j, "", "input_checks", Shape::kObject)) {  // the verdict page reads it
    c.member(*ic, "input_checks", "status", Shape::kString);
    if (const json* fs = c.member(*ic, "input_checks", "findings", Shape::kArray))
      for (std::size_t i = 0; i < fs->size(); ++i) c.is((*fs)[i], "input_checks.findings", Shape::kObject);
  }
  c.array(j, "", "bias", Shape::kNumber, 3);
  c.array(j, "", "scale_factor", Shape::kNumber, 3);
  check_rows3(c, *c.member(j, "", "misalignment", Shape::kArray, true), "misalignment");
  const json& sigma = *c.member(j, "", "sigma", Shape::kObject, true);
  c.array(sigma, "sigma", "bias", Shape::kNumber, 3);
  c.array(sigma, "sigma", "scale_factor", Shape::kNumber, 3);
  const auto sm = sigma.find("misalignment");
  if (sm == sigma.end()) c.fail("sigma.misalignment", "is missing");
  if (sm->is_array())
    check_rows3(c, *sm, "sigma.misalignment");
  else if (sm->is_object())
    for (const auto& [k, v] : sm->items()) c.is(v, "sigma.misalignment." + k, Shape::kNumber);
  else
    c.fail("sigma.misalignment", "must be a 3x3 matrix or an object of angles");
  const json& segments = c.array(j, "", "segments_used", Shape::kObject, 0, kMaxRows);
  const json* t = c.member(j, "", "table", Shape::kObject);
  const bool table = t != nullptr;
  if (t) c.member(*t, "table", "azimuth_estimated", Shape::kBool);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string at = "segments_used[" + std::to_string(i) + "]";
    const json& s = segments[i];
    if (!gyro) {
      for (const char* k : {"residual_before_mps2", "residual_mps2"}) c.member(s, at, k, Shape::kNumber);
    } else if (table) {
      c.array(s, at, "residual_before_rad_s", Shape::kNumber, 3);
      c.array(s, at, "residual_rad_s", Shape::kNumber, 3);
      for (const char* k : {"kind", "run"}) c.member(s, at, k, Shape::kString);
      c.member(s, at, "rate_deg_s", Shape::kNumber);
    } else {
      for (const char* k : {"residual_before_rad", "residual_rad"}) c.member(s, at, k, Shape::kNumber);
    }
  }
  if (gyro && j.contains("scale_factor_nonlinearity_ppm")) {
    c.array(j, "", "scale_factor_nonlinearity_ppm", Shape::kNumberOrNull, 3);
    c.array(j, "", "scale_factor_asymmetry_ppm", Shape::kNumberOrNull, 3);
  }
  if (const json* runs = c.member(j, "", "runs", Shape::kArray)) {
    for (std::size_t i = 0; i < runs->size(); ++i) {
      const std::string at = "runs[" + std::to_string(i) + "]";
      c.is((*runs)[i], at, Shape::kObject);
      c.member((*runs)[i], at, "name", Shape::kString);
      c.array((*runs)[i], at, "table_axis_b", Shape::kNumber, 3);
    }
  }
}

void check_alignment(const Shape& c, const json& a) {
  for (const char* k : {"roll_deg", "pitch_deg", "yaw_deg"}) c.member(a, "", k, Shape::kNumberOrNull);
  c.member(a, "", "method", Shape::kString);
  c.member(a, "", "heading_observable", Shape::kBool);
  for (const char* k : {"sigma_deg", "predicted_sigma_deg", "coarse", "fine"}) c.member(a, "", k, Shape::kObject, true);
  for (const char* k : {"roll", "pitch", "yaw"}) {
    c.member(a["sigma_deg"], "sigma_deg", k, Shape::kNumberOrNull);
    c.member(a["predicted_sigma_deg"], "predicted_sigma_deg", k, Shape::kNumberOrNull);
  }
  const json& coarse = a["coarse"];
  c.member(coarse, "coarse", "stopped_by_rule", Shape::kBool);
  for (const char* k : {"stop_time_s", "threshold_deg"}) c.member(coarse, "coarse", k, Shape::kNumber);
  for (const char* k : {"window_s", "roll_deg", "pitch_deg", "yaw_deg"})
    c.member(coarse, "coarse", k, Shape::kNumberOrNull);
  c.member(a["fine"], "fine", "duration_s", Shape::kNumberOrNull);
  const json* e = c.member(a, "", "errors_vs_reference", Shape::kObject);
  if (!e) return;
  for (const char* stage : {"coarse", "fine"}) {
    const std::string at = std::string("errors_vs_reference.") + stage;
    const json& s = *c.member(*e, "errors_vs_reference", stage, Shape::kObject, true);
    for (const char* ang : {"roll", "pitch", "yaw"}) {
      const json& x = *c.member(s, at, ang, Shape::kObject, true);
      for (const char* k : {"mean", "max", "std", "rmse"}) c.member(x, at + "." + ang, k, Shape::kNumberOrNull);
    }
  }
  const json& fin = *c.member(*e, "errors_vs_reference", "final", Shape::kObject, true);
  for (const char* ang : {"roll", "pitch", "yaw"})
    c.member(fin, "errors_vs_reference.final", ang, Shape::kNumberOrNull);
}

void check_inspect(const Shape& c, const json& j) {
  if (const json* dt = c.member(j, "", "dt_s", Shape::kObject)) c.member(*dt, "dt_s", "median", Shape::kNumber);
  if (const json* h = c.member(j, "", "dt_histogram", Shape::kObject)) {
    c.array(*h, "dt_histogram", "edges_s", Shape::kNumber, 0, 100000);
    c.array(*h, "dt_histogram", "counts", Shape::kNumber, 0, 100000);
  }
}

void check_history(const Shape& c, const json& h) {
  c.member(h, "", "serial", Shape::kString);
  const json& sessions = c.array(h, "", "sessions", Shape::kObject, 0, 10000000);
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    const std::string at = "sessions[" + std::to_string(i) + "]";
    for (const char* k : {"date", "operator"}) c.member(sessions[i], at, k, Shape::kString);
    const json& stages = c.array(sessions[i], at, "stages", Shape::kObject, 0, 100);
    for (std::size_t k = 0; k < stages.size(); ++k)
      for (const char* key : {"stage", "verdict"})
        c.member(stages[k], at + ".stages[" + std::to_string(k) + "]", key, Shape::kString);
  }
  const json& params = *c.member(h, "", "parameters", Shape::kObject, true);
  for (const auto& [name, p] : params.items()) {
    const std::string at = "parameters." + name;
    c.is(p, at, Shape::kObject);
    const json& values = c.array(p, at, "values", Shape::kNumber, 0, 10000000);
    c.array(p, at, "sigmas", Shape::kNumber, values.size());
    c.member(p, at, "mean", Shape::kNumber);
    c.member(p, at, "n", Shape::kNumber);
    c.member(p, at, "note", Shape::kString);
    if (const json* r = c.member(p, at, "repeatability", Shape::kNumberOrNull, true); r->is_number())
      for (const char* k : {"repeatability_lo", "repeatability_hi"}) c.member(p, at, k, Shape::kNumber, true);
  }
}

void check_manifest(const Shape& c, const json& m) {
  c.member(m, "", "serial", Shape::kString);
  const json* stages = c.member(m, "", "stages", Shape::kObject);
  if (!stages) return;
  for (const auto& [name, s] : stages->items()) {
    const std::string at = "stages." + name;
    c.is(s, at, Shape::kObject);
    c.member(s, at, "exit_code", Shape::kNumber);
    for (const char* k : {"fingerprint", "blocked_by"}) c.member(s, at, k, Shape::kString);
    if (const json* t = c.member(s, at, "finished", Shape::kString); t && t->get<std::string>().size() < 16)
      c.fail(at + ".finished", "must be a time as YYYY-MM-DDTHH:MM...");
  }
}

// The columns each figure reads, and time that runs forward.
void check_csv(const std::filesystem::path& file, const Csv& csv, const std::vector<std::string>& required) {
  const Shape c(file);
  for (const auto& col : required)
    if (!csv.has(col)) c.fail(col, "is a column the report needs and the file lacks");
  if (!csv.has("t_s")) return;
  const std::vector<double>& t = csv.col("t_s");
  if (t.empty()) c.fail("t_s", "has no rows");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) c.fail("t_s", "row " + std::to_string(i + 1) + " is not a finite time");
    if (i > 0 && t[i] < t[i - 1]) c.fail("t_s", "row " + std::to_string(i + 1) + " goes back in time");
  }
}

}  // namespace

void validate_results(const Results& r) {
  const auto& d = r.dir;
  if (r.noise) check_noise(Shape(d / "noise.json"), *r.noise), check_provenance(Shape(d / "noise.json"), *r.noise);
  if (r.accel)
    check_calibration(Shape(d / "accel_calibration.json"), *r.accel, false),
        check_provenance(Shape(d / "accel_calibration.json"), *r.accel);
  if (r.gyro)
    check_calibration(Shape(d / "gyro_calibration.json"), *r.gyro, true),
        check_provenance(Shape(d / "gyro_calibration.json"), *r.gyro);
  if (r.alignment)
    check_alignment(Shape(d / "alignment.json"), *r.alignment),
        check_provenance(Shape(d / "alignment.json"), *r.alignment);
  if (r.inspect)
    check_inspect(Shape(d / "inspect.json"), *r.inspect), check_provenance(Shape(d / "inspect.json"), *r.inspect);
  if (r.history) check_history(Shape(d / "history.json"), *r.history);
  if (r.manifest) check_manifest(Shape(d / "manifest.json"), *r.manifest);
  if (r.thermal)
    check_thermal(*r.thermal, d / "thermal_calibration.json"),
        check_provenance(Shape(d / "thermal_calibration.json"), *r.thermal);
  if (r.alignment_csv) {
    std::vector<std::string> cols = {"t_s", "yaw_window_std_deg"};
    for (const char* a : {"roll", "pitch", "yaw"})
      for (const std::string& f : {std::string("coarse_") + a + "_deg", std::string("fine_") + a + "_deg",
                                   std::string("fine_") + a + "_sigma_deg"})
        cols.push_back(f);
    if (r.alignment_csv->has("yaw_error_deg"))
      for (const char* a : {"roll", "pitch"}) cols.push_back(std::string(a) + "_error_deg");
    check_csv(d / "alignment.csv", *r.alignment_csv, cols);
  }
  if (r.preprocessing) {
    std::vector<std::string> cols = {"t_s"};
    for (const char* ch : {"gx", "gy", "gz", "ax", "ay", "az"})
      if (r.preprocessing->has(std::string(ch) + "_raw"))
        cols.insert(cols.end(), {std::string(ch) + "_cleaned", std::string(ch) + "_lowpassed"});
    check_csv(d / "preprocessing.csv", *r.preprocessing, cols);
  }
}

Results load_results(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir.string(), 0, 0, "not a folder of results");
  Results r;
  r.dir = dir;
  r.noise = json_if(dir / "noise.json", r.files);
  r.allan = csv_if(dir / "allan.csv", r.files);
  r.accel = json_if(dir / "accel_calibration.json", r.files);
  r.gyro = json_if(dir / "gyro_calibration.json", r.files);
  r.alignment = json_if(dir / "alignment.json", r.files);
  r.alignment_csv = csv_if(dir / "alignment.csv", r.files);
  r.preprocessing = csv_if(dir / "preprocessing.csv", r.files);
  r.inspect = json_if(dir / "inspect.json", r.files);
  r.history = json_if(dir / "history.json", r.files);
  r.thermal = json_if(dir / "thermal_calibration.json", r.files);
  std::vector<std::filesystem::path> not_results;  // the manifest names the stages; it is not a result
  r.manifest = json_if(dir / "manifest.json", not_results);
  if (r.files.empty())
    throw InputError(dir.string(), 0, 0,
                     "no result file (noise.json, allan.csv, accel_calibration.json, gyro_calibration.json, "
                     "alignment.json, alignment.csv, "
                     "preprocessing.csv, inspect.json, thermal_calibration.json)");
  validate_results(r);
  return r;
}

}  // namespace inswb::report::detail

#include <cmath>
#include <inswb/devices/reference_io.hpp>
#include <inswb/devices/units.hpp>

#include "text_scan.hpp"

namespace inswb {

ReferenceAttitude read_reference_attitude(const std::filesystem::path& path) {
  const detail::MappedText text(path);
  detail::LineReader reader(text.view(), path);
  detail::Line line;
  std::vector<detail::FieldRef> f;
  bool header = false;
  ReferenceAttitude ref;
  ref.source = path.string();
  while (reader.next(line)) {
    if (detail::is_blank_or_comment(line.text, "#")) continue;
    detail::split_csv(line.text, f);
    if (!header) {
      const char* names[4] = {"t", "roll", "pitch", "yaw"};
      if (f.size() != 4) detail::fail(path, line.number, 0, "the header must be t,roll,pitch,yaw (degrees)");
      for (int i = 0; i < 4; ++i) {
        if (detail::trim(f[i].text) != names[i])
          detail::fail(path, line.number, f[i].column, "the header must be t,roll,pitch,yaw (degrees)");
      }
      header = true;
      continue;
    }
    if (f.size() != 4) detail::fail(path, line.number, 0, "expected 4 fields, found " + std::to_string(f.size()));
    double v[4];
    for (int i = 0; i < 4; ++i) {
      if (!detail::parse_double(f[i].text, v[i]) || !std::isfinite(v[i]))
        detail::fail(path, line.number, f[i].column,
                     "'" + std::string(detail::trim(f[i].text)) + "' is not a finite number");
    }
    if (!ref.t_s.empty() && v[0] <= ref.t_s.back())
      detail::fail(path, line.number, f[0].column, "time does not increase");
    ref.t_s.push_back(v[0]);
    ref.euler_nb.push_back({units::deg_to_rad(v[1]), units::deg_to_rad(v[2]), units::deg_to_rad(v[3])});
  }
  if (ref.t_s.empty())
    detail::fail(path, line.number, 0, header ? "no reference rows" : "empty file: expected a header t,roll,pitch,yaw");
  return ref;
}

}  // namespace inswb

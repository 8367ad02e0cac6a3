#include <cstdio>
#include <inswb/app/json_io.hpp>
#include <inswb/app/text.hpp>
#include <inswb/calib/confidence.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/session/junit.hpp>
#include <sstream>
#include <string_view>

namespace inswb::session {
namespace {

// XML 1.0 text: the five entities; bytes that are not UTF-8 (a serial or a file name from a foreign
// file system) become U+FFFD, and the characters XML 1.0 forbids (C0 controls but tab, LF and CR;
// U+FFFE, U+FFFF) are dropped, so that the file is well-formed whatever the names hold.
std::string xml(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t bad = app::invalid_utf8_at(std::string_view(s).substr(i, 4));
    const auto c = static_cast<unsigned char>(s[i]);
    if (bad == 0) {
      o += "\xEF\xBF\xBD";
      ++i;
      continue;
    }
    const std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    if (n > 1) {
      const std::string seq = s.substr(i, n);
      if (seq != "\xEF\xBF\xBE" && seq != "\xEF\xBF\xBF") o += seq;
      i += n;
      continue;
    }
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        if (c >= 0x20 || c == '\n' || c == '\t' || c == '\r') o += static_cast<char>(c);
    }
    ++i;
  }
  return o;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", s);
  return b;
}

std::string stage_case(const std::string& serial, const StageOutcome& o) {
  std::string s = "    <testcase classname=\"inswb." + xml(serial) + ".stages\" name=\"" + xml(stage_name(o.stage)) +
                  "\" time=\"" + seconds(o.seconds) + "\">";
  switch (o.kind) {
    case StageOutcome::Kind::kNotSelected:
      s += "<skipped message=\"not selected (--only/--from)\"/>";
      break;
    case StageOutcome::Kind::kBlocked:
      s += "<skipped message=\"" + xml(o.message) + "\"/>";
      break;
    case StageOutcome::Kind::kUnchanged:
      s += "<system-out>" + xml(o.message) + "</system-out>";
      break;
    case StageOutcome::Kind::kRan:
      if (o.code != 0) s += "<failure message=\"exit " + std::to_string(o.code) + "\">" + xml(o.message) + "</failure>";
  }
  return s + "</testcase>\n";
}

// The level as the file holds it: the shortest decimal that reads back (0.95, 0.682689492137086).
std::string level_value(double level) {
  char b[40];
  std::snprintf(b, sizeof b, "%.15g", level);
  return b;
}

std::string spec_case(const std::string& serial, const SpecRecord& o) {
  const std::string level = calib::confidence_label(o.confidence);
  std::ostringstream what;
  what.precision(6);
  what << o.verdict << " at " << level << " confidence: measured " << o.measured << " [" << o.lo << ", " << o.hi
       << "] (" << level << " bounds), limit " << o.limit << " (SI; " << o.source << ")";
  std::string s = "    <testcase classname=\"inswb." + xml(serial) + ".spec\" name=\"" + xml(o.axis + " " + o.term) +
                  "\" time=\"0\">";
  if (o.verdict == "FAIL")
    s += "<failure message=\"" + xml(what.str()) + "\"/>";
  else
    s += "<system-out>" + xml(what.str()) + "</system-out>";
  return s + "</testcase>\n";
}

}  // namespace

SpecOutcomes spec_outcomes(const std::filesystem::path& noise_json) {
  std::error_code ec;
  if (!std::filesystem::exists(noise_json, ec)) return {};
  app::NoiseRecord n = app::load_noise(noise_json);
  return {n.confidence, std::move(n.spec)};
}

void write_junit(const std::filesystem::path& path, const std::string& serial, const std::vector<StageOutcome>& stages,
                 const SpecOutcomes& outcomes) {
  const std::vector<SpecRecord>& spec = outcomes.lines;
  std::size_t failures = 0, skipped = 0;
  double time = 0.0;
  for (const auto& s : stages) {
    failures += s.kind == StageOutcome::Kind::kRan && s.code != 0;
    skipped += s.kind == StageOutcome::Kind::kBlocked || s.kind == StageOutcome::Kind::kNotSelected;
    time += s.seconds;
  }
  for (const auto& s : spec) failures += s.verdict == "FAIL";
  AtomicFile f(path);
  f.stream() << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             << "<testsuites name=\"inswb\" tests=\"" << stages.size() + spec.size() << "\" failures=\"" << failures
             << "\">\n"
             << "  <testsuite name=\"inswb session " << xml(serial) << "\" tests=\"" << stages.size() + spec.size()
             << "\" failures=\"" << failures << "\" errors=\"0\" skipped=\"" << skipped << "\" time=\"" << seconds(time)
             << "\">\n";
  if (outcomes.confidence)  // JUnit's <properties> come first in a testsuite
    f.stream() << "    <properties>\n      <property name=\"confidence\" value=\"" << level_value(*outcomes.confidence)
               << "\"/>\n    </properties>\n";
  for (const auto& s : stages) f.stream() << stage_case(serial, s);
  for (const auto& s : spec) f.stream() << spec_case(serial, s);
  f.stream() << "  </testsuite>\n</testsuites>\n";
  f.commit();
}

}  // namespace inswb::session

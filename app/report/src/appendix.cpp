// The appendix: where every figure of the report came from.
#include "appendix.hpp"

#include <algorithm>

#include "text.hpp"

namespace inswb::report::detail {
namespace {

using nlohmann::json;

// Every result file and every input its provenance lists, once each (by hash).
Document::Rows file_rows(const Results& r, const AppendixInfo& info) {
  Document::Rows rows;
  std::vector<std::string> seen;
  for (const auto& file : r.files) {
    const std::string sha = info.sha256 ? info.sha256(file) : "";
    rows.push_back({file.filename().string() + " (result)", sha});
    seen.push_back(sha);
  }
  for (const auto* j : {&r.accel, &r.gyro, &r.noise, &r.inspect, &r.alignment, &r.thermal}) {
    if (!*j || !(**j).contains("provenance")) continue;
    const json& inputs = arr((**j)["provenance"], "inputs");
    for (const auto& in : inputs) {
      const std::string path = str(in, "path");
      const bool hashed = in.contains("sha256") && in["sha256"].is_string();
      const std::string sha = hashed ? in["sha256"].get<std::string>() : "(a stream, read once: not hashed)";
      if (hashed && std::find(seen.begin(), seen.end(), sha) != seen.end()) continue;
      seen.push_back(sha);
      rows.push_back({path + " (input of " + str((**j)["provenance"], "command", "?") + ")", sha});
    }
  }
  return rows;
}

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>().empty() ? "(empty)" : v.get<std::string>();
  return v.dump();
}

}  // namespace

void appendix(Document& doc, const Results& r, const AppendixInfo& info) {
  doc.new_page();
  doc.heading("Appendix A: provenance");
  doc.paragraph("SHA-256 of every result file read and of every input its provenance lists. inswb " + info.version +
                    "; report rendered with --backend " + info.backend + " at " + std::to_string(info.dpi) + " dpi.",
                8.5);
  doc.table({"file", "SHA-256"}, file_rows(r, info), {168, 335});
  doc.heading("Appendix B: resolved options");
  doc.paragraph("The options each command ran with, after the profile, the session file and the defaults.", 8.5);
  for (const auto* j : {&r.accel, &r.gyro, &r.noise, &r.inspect, &r.alignment, &r.thermal}) {
    if (!*j || !(**j).contains("provenance")) continue;
    const json& pv = (**j)["provenance"];
    Document::Rows rows;
    const json options = pv.contains("options") && pv["options"].is_object() ? pv["options"] : json::object();
    for (const auto& [key, v] : options.items()) rows.push_back({key, value_text(v)});
    if (rows.empty()) continue;
    doc.subheading("inswb " + str(pv, "command", "?"));
    doc.table({"option", "value"}, rows, {130, 373});
  }
}

}  // namespace inswb::report::detail

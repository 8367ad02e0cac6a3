#pragma once
// Private: report.html, one self-contained page (docs/report.md "The HTML page"): styles, scripts
// (dygraphs from Debian, inline) and figures in the file, the charts drawn interactively from the
// specs their PNGs were drawn from. The same bytes for the same calls: no time, ids from counters.
#include <filesystem>
#include <string>
#include <vector>

#include "document.hpp"

namespace inswb::report::detail {

class HtmlDocument final : public Document {
 public:
  /// `title`: the page's <title>.
  explicit HtmlDocument(std::string title);

  void title(const std::string& text) override;       // <h1>; the contents follow the first
  void heading(const std::string& text) override;     // <h2> with an id, listed in the contents
  void subheading(const std::string& text) override;  // <h3>
  void paragraph(const std::string& text, double size = 9.5, bool mono = false) override;
  /// A table of class "report-table"; PASS, MARGINAL and FAIL in a cell as spans of class
  /// "verdict pass|marginal|fail" (the cell's text unchanged). The widths are the PDF's: unused.
  void table(const std::vector<std::string>& header, const Rows& rows, const std::vector<double>& widths_pt) override;
  /// The charts interactively (a grid of them for columns > 1), else the PNG inline (read now).
  void figure(const Figure& figure) override;
  void new_page() override {}  // a page has no pages: the headings divide it

  /// The whole page.
  std::string str() const;
  /// Writes str() to a temporary name beside `path` and renames it into place; std::runtime_error
  /// naming the file when either fails.
  void write(const std::filesystem::path& path) const;

 private:
  std::string page_title_;
  std::string body_;
  std::size_t contents_at_ = 0;  // where in body_ the contents go: after the first title
  bool titled_ = false;
  std::vector<std::pair<std::string, std::string>> contents_;  // id, heading
  int charts_ = 0, figures_ = 0;
};

}  // namespace inswb::report::detail

#pragma once
// Private: what the report's sections write into, once, for every output: the PDF (pdf.hpp) and
// the self-contained HTML page (html.hpp) hold the same headings, tables and figures because the
// sections write them through this interface.
#include <string>
#include <vector>

#include "figures.hpp"

namespace inswb::report::detail {

class Document {
 public:
  using Rows = std::vector<std::vector<std::string>>;
  virtual ~Document() = default;
  virtual void title(const std::string& text) = 0;    // the document's title
  virtual void heading(const std::string& text) = 0;  // starts a section
  virtual void subheading(const std::string& text) { paragraph(text, 10.5); }
  virtual void paragraph(const std::string& text, double size = 9.5, bool mono = false) = 0;
  /// `widths_pt`: the PDF's column widths (the HTML lays its columns out itself).
  virtual void table(const std::vector<std::string>& header, const Rows& rows,
                     const std::vector<double>& widths_pt) = 0;
  /// The PDF places the PNG; the HTML draws `figure.charts` interactively (the PNG when it has none).
  virtual void figure(const Figure& figure) = 0;
  virtual void new_page() = 0;
};

/// Writes every call into each of the documents, in order.
class Documents final : public Document {
 public:
  explicit Documents(std::vector<Document*> docs) : docs_(std::move(docs)) {}
  void title(const std::string& t) override {
    for (auto* d : docs_) d->title(t);
  }
  void heading(const std::string& t) override {
    for (auto* d : docs_) d->heading(t);
  }
  void subheading(const std::string& t) override {
    for (auto* d : docs_) d->subheading(t);
  }
  void paragraph(const std::string& t, double size = 9.5, bool mono = false) override {
    for (auto* d : docs_) d->paragraph(t, size, mono);
  }
  void table(const std::vector<std::string>& h, const Rows& r, const std::vector<double>& w) override {
    for (auto* d : docs_) d->table(h, r, w);
  }
  void figure(const Figure& f) override {
    for (auto* d : docs_) d->figure(f);
  }
  void new_page() override {
    for (auto* d : docs_) d->new_page();
  }

 private:
  std::vector<Document*> docs_;
};

}  // namespace inswb::report::detail

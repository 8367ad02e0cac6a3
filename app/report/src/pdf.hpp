#pragma once
// Private: the multi-page A4 PDF, composed with cairo (vector text in DejaVu Sans, so σ, τ, °, √
// show; figures placed as high-resolution PNGs).
#include <filesystem>
#include <string>
#include <vector>

#include "document.hpp"

typedef struct _cairo_surface cairo_surface_t;
typedef struct _cairo cairo_t;

namespace inswb::report::detail {

class PdfDocument final : public Document {
 public:
  explicit PdfDocument(const std::filesystem::path& path);
  ~PdfDocument() override;
  PdfDocument(const PdfDocument&) = delete;
  PdfDocument& operator=(const PdfDocument&) = delete;

  void title(const std::string& text) override;    // large, on the current page
  void heading(const std::string& text) override;  // starts a section (new page if little room)
  void paragraph(const std::string& text, double size = 9.5, bool mono = false) override;
  void table(const std::vector<std::string>& header, const Rows& rows, const std::vector<double>& widths_pt) override;
  void figure(const Figure& figure) override;
  void new_page() override;
  /// Closes the file; throws std::runtime_error when cairo reports an error.
  int finish();

 private:
  void need(double height_pt);
  double text_line(const std::string& text, double x, double size, bool bold, bool mono);
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  double y_ = 0.0;
  int pages_ = 1;
  bool finished_ = false;
};

}  // namespace inswb::report::detail

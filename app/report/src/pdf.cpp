#include "pdf.hpp"

#include <cairo-pdf.h>
#include <cairo.h>

#include <algorithm>
#include <stdexcept>

namespace inswb::report::detail {
namespace {

constexpr double kWidth = 595.28, kHeight = 841.89, kMargin = 46.0;  // A4 in points

void set_font(cairo_t* cr, double size, bool bold, bool mono) {
  cairo_select_font_face(cr, mono ? "DejaVu Sans Mono" : "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double advance(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Words that fit in `width` at the current font, the rest returned; a word longer than the
// line (a JSON dump, a path) is cut at a UTF-8 character boundary.
std::string fit_line(cairo_t* cr, const std::string& text, double width, std::string* rest) {
  std::string line;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find(' ', pos);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(pos, end - pos);
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (advance(cr, candidate) > width) {
      if (!line.empty()) break;
      std::size_t cut = word.size();
      while (cut > 1 && advance(cr, word.substr(0, cut)) > width) {
        --cut;
        while (cut > 1 && (static_cast<unsigned char>(word[cut]) & 0xC0) == 0x80) --cut;
      }
      *rest = word.substr(cut) + text.substr(end);
      return word.substr(0, cut);
    }
    line = candidate;
    pos = end + 1;
  }
  *rest = pos < text.size() ? text.substr(pos) : "";
  return line;
}

}  // namespace

PdfDocument::PdfDocument(const std::filesystem::path& path) {
  surface_ = cairo_pdf_surface_create(path.string().c_str(), kWidth, kHeight);
  cr_ = cairo_create(surface_);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot create " + path.string());
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_TITLE, "inswb characterization report");
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "inswb");
  y_ = kMargin;
}

PdfDocument::~PdfDocument() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void PdfDocument::new_page() {
  cairo_show_page(cr_);
  ++pages_;
  y_ = kMargin;
}

void PdfDocument::need(double h) {
  if (y_ + h > kHeight - kMargin) new_page();
}

double PdfDocument::text_line(const std::string& text, double x, double size, bool bold, bool mono) {
  set_font(cr_, size, bold, mono);
  cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
  cairo_move_to(cr_, x, y_ + size);
  cairo_show_text(cr_, text.c_str());
  return size * 1.35;
}

void PdfDocument::title(const std::string& text) { y_ += text_line(text, kMargin, 22, true, false) + 10; }

void PdfDocument::heading(const std::string& text) {
  need(120);
  y_ += 8;
  y_ += text_line(text, kMargin, 14, true, false) + 4;
  cairo_set_source_rgb(cr_, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr_, 0.6);
  cairo_move_to(cr_, kMargin, y_);
  cairo_line_to(cr_, kWidth - kMargin, y_);
  cairo_stroke(cr_);
  y_ += 6;
}

void PdfDocument::paragraph(const std::string& text, double size, bool mono) {
  set_font(cr_, size, false, mono);
  std::string rest = text;
  while (!rest.empty()) {
    std::string next;
    const std::string line = fit_line(cr_, rest, kWidth - 2 * kMargin, &next);
    need(size * 1.35);
    y_ += text_line(line, kMargin, size, false, mono);
    rest = next;
  }
  y_ += 3;
}

namespace {

// A verdict word in its colour (green, amber, red); other text near-black.
void cell_colour(cairo_t* cr, const std::string& cell, bool bold) {
  if (!bold && cell == "PASS")
    cairo_set_source_rgb(cr, 0.05, 0.5, 0.15);
  else if (!bold && cell == "MARGINAL")
    cairo_set_source_rgb(cr, 0.75, 0.45, 0.0);
  else if (!bold && cell == "FAIL")
    cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
  else
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
}

// A digest (64 hex digits) is set in the mono face, narrow enough to stay on one line.
bool is_digest(const std::string& cell) {
  return cell.size() >= 40 && cell.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace

void PdfDocument::table(const std::vector<std::string>& header, const Rows& rows, const std::vector<double>& widths) {
  const double size = 8.5, line_h = size * 1.3, pad = size * 0.25;
  // Each cell wrapped to its column: a row is as tall as its longest cell.
  const auto draw_row = [&](const std::vector<std::string>& cells, bool bold) {
    const auto cell_font = [&](const std::string& cell) {
      set_font(cr_, size, bold || cell == "FAIL" || cell == "PASS" || cell == "MARGINAL", is_digest(cell));
    };
    std::vector<std::vector<std::string>> lines(std::min(cells.size(), widths.size()));
    std::size_t most = 1;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      cell_font(cells[i]);
      std::string rest = cells[i];
      while (!rest.empty()) {
        std::string next;
        lines[i].push_back(fit_line(cr_, rest, widths[i] - 4, &next));
        rest = next;
      }
      most = std::max(most, lines[i].size());
    }
    const double row_h = static_cast<double>(most) * line_h + 2 * pad;
    need(row_h);
    double x = kMargin;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      cell_colour(cr_, cells[i], bold);
      cell_font(cells[i]);
      for (std::size_t l = 0; l < lines[i].size(); ++l) {
        cairo_move_to(cr_, x + 2, y_ + pad + size + static_cast<double>(l) * line_h);
        cairo_show_text(cr_, lines[i][l].c_str());
      }
      x += widths[i];
    }
    y_ += row_h;
    cairo_set_source_rgb(cr_, bold ? 0.3 : 0.85, bold ? 0.3 : 0.85, bold ? 0.3 : 0.85);
    cairo_set_line_width(cr_, bold ? 0.8 : 0.4);
    cairo_move_to(cr_, kMargin, y_);
    cairo_line_to(cr_, x, y_);
    cairo_stroke(cr_);
  };
  need(3 * (line_h + 2 * pad));
  draw_row(header, true);
  for (const auto& r : rows) draw_row(r, false);
  y_ += 8;
}

void PdfDocument::figure(const Figure& fig) {
  const std::filesystem::path& png = fig.png;
  const std::string& caption = fig.caption;
  cairo_surface_t* img = cairo_image_surface_create_from_png(png.string().c_str());
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    throw std::runtime_error("cannot read the figure " + png.string());
  }
  const double w = kWidth - 2 * kMargin;
  const double scale = w / cairo_image_surface_get_width(img);
  const double h = cairo_image_surface_get_height(img) * scale;
  need(h + 34);
  cairo_save(cr_);
  cairo_translate(cr_, kMargin, y_);
  cairo_scale(cr_, scale, scale);
  cairo_set_source_surface(cr_, img, 0, 0);
  cairo_paint(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(img);
  y_ += h + 4;
  paragraph(caption, 8.5);
  y_ += 6;
}

int PdfDocument::finish() {
  if (finished_) return pages_;
  cairo_show_page(cr_);
  cairo_destroy(cr_);
  cr_ = nullptr;
  cairo_surface_finish(surface_);
  const cairo_status_t s = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  finished_ = true;
  if (s != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("PDF: ") + cairo_status_to_string(s));
  return pages_;
}

}  // namespace inswb::report::detail

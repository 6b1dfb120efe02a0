#include "learner/curve_chart.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace copo::learner {
namespace {

struct Rgb {
  double r, g, b;
};
const Rgb kPalette[] = {{0.84, 0.15, 0.16}, {0.12, 0.47, 0.71}, {0.17, 0.63, 0.17},
                        {0.58, 0.40, 0.74}, {1.00, 0.50, 0.05}, {0.55, 0.34, 0.29},
                        {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}};

std::string tick_text(double v, bool steps) {
  char buf[32];
  if (steps && std::fabs(v) >= 1e6)
    std::snprintf(buf, sizeof buf, "%gM", v / 1e6);
  else if (steps && std::fabs(v) >= 1e3)
    std::snprintf(buf, sizeof buf, "%gk", v / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A "nice" tick step for a range: 1, 2 or 5 times a power of ten, about `n` ticks.
double nice_step(double range, int n) {
  const double raw = range / std::max(1, n);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

}  // namespace

std::vector<Curve> read_curves(const std::vector<std::string>& specs, const std::string& column,
                               int smooth, int points, const std::string& band_column) {
  std::vector<Curve> curves;
  for (const std::string& spec : specs) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      throw std::runtime_error("curve '" + spec + "': expected LABEL=RUN_DIR[,RUN_DIR...]");
    std::vector<ProgressTable> tables;
    std::string rest = spec.substr(eq + 1);
    for (size_t start = 0; start <= rest.size();) {
      const size_t comma = std::min(rest.find(',', start), rest.size());
      std::string path = rest.substr(start, comma - start);
      if (std::filesystem::is_directory(path)) path += "/progress.csv";
      tables.push_back(ProgressTable::read(path));
      start = comma + 1;
    }
    curves.push_back(make_curve(spec.substr(0, eq), tables, column, smooth, points, band_column));
  }
  return curves;
}

void write_curve_chart(const std::vector<Curve>& curves, const ChartOptions& o) {
  double x0 = 0, x1 = 1, y0 = 1e300, y1 = -1e300;
  for (const auto& c : curves) {
    x1 = std::max(x1, c.x.back());
    for (size_t k = 0; k < c.x.size(); ++k) {
      y0 = std::min(y0, c.lo[k]);
      y1 = std::max(y1, c.hi[k]);
    }
  }
  if (o.column.find("rate") != std::string::npos)
    y0 = 0, y1 = std::max(1e-3, std::min(1.0, y1 * 1.05));
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  const double pad = (y1 - y0) * 0.04;
  if (o.column.find("rate") == std::string::npos) y0 -= pad, y1 += pad;

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, o.width, o.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double L = 80, R = o.width - 20, T = 50, B = o.height - 60;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (R - L); };
  auto py = [&](double y) { return B - (y - y0) / (y1 - y0) * (B - T); };
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  // Grid and ticks.
  cairo_set_line_width(cr, 1);
  const double xs = nice_step(x1 - x0, 8), ys = nice_step(y1 - y0, 6);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-9; x += xs) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, px(x), T);
    cairo_line_to(cr, px(x), B);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    const std::string s = tick_text(x, true);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    cairo_move_to(cr, px(x) - e.width / 2, B + 18);
    cairo_show_text(cr, s.c_str());
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-9; y += ys) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, L, py(y));
    cairo_line_to(cr, R, py(y));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    const std::string s = tick_text(std::fabs(y) < 1e-12 ? 0.0 : y, false);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    cairo_move_to(cr, L - e.width - 8, py(y) + 4);
    cairo_show_text(cr, s.c_str());
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_stroke(cr);
  cairo_move_to(cr, (L + R) / 2 - 30, o.height - 20);
  cairo_show_text(cr, "env steps");
  cairo_save(cr);
  cairo_move_to(cr, 22, (T + B) / 2 + 40);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, (o.ylabel.empty() ? o.column : o.ylabel).c_str());
  cairo_restore(cr);
  cairo_set_font_size(cr, 16);
  cairo_move_to(cr, L, 30);
  cairo_show_text(cr, (o.title.empty() ? o.column : o.title).c_str());
  cairo_set_font_size(cr, 13);
  // Bands, lines, phases, legend.
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_clip(cr);
  for (size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    const Rgb col = kPalette[i % 8];
    cairo_set_source_rgba(cr, col.r, col.g, col.b, 0.18);
    cairo_move_to(cr, px(c.x[0]), py(c.hi[0]));
    for (size_t k = 1; k < c.x.size(); ++k) cairo_line_to(cr, px(c.x[k]), py(c.hi[k]));
    for (size_t k = c.x.size(); k-- > 0;) cairo_line_to(cr, px(c.x[k]), py(c.lo[k]));
    cairo_close_path(cr);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    cairo_set_line_width(cr, 2.2);
    cairo_move_to(cr, px(c.x[0]), py(c.mean[0]));
    for (size_t k = 1; k < c.x.size(); ++k) cairo_line_to(cr, px(c.x[k]), py(c.mean[k]));
    cairo_stroke(cr);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.2);
    for (double p : c.phase_x) {
      cairo_move_to(cr, px(p), T);
      cairo_line_to(cr, px(p), B);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  cairo_reset_clip(cr);
  for (size_t i = 0; i < curves.size(); ++i) {
    const Rgb col = kPalette[i % 8];
    const double ly = T + 18 + 20 * i;
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, L + 12, ly - 4);
    cairo_line_to(cr, L + 36, ly - 4);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, L + 42, ly);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s (%d seed%s%s)", curves[i].label.c_str(), curves[i].seeds,
                  curves[i].seeds == 1 ? "" : "s",
                  curves[i].phase_x.empty() ? "" : "; dashed: curriculum phases");
    cairo_show_text(cr, buf);
  }
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surface, o.out.c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cannot write " + o.out);
}

}  // namespace copo::learner

#include "sim/render/road_painter.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <vector>

#include "sim/scene_catalog.h"

namespace copo::render {
namespace {

using sim::Lane;
using sim::LineType;

// Lanes are traced as polylines with a vertex every half metre: smooth enough for the arcs at
// any picture size used here.
constexpr double kTraceStepM = 0.5;

void trace_offset(cairo_t* cr, const WorldView& v, const Lane& lane, double l, double s0,
                  double s1) {
  const int n = std::max(2, static_cast<int>(std::ceil((s1 - s0) / kTraceStepM)) + 1);
  for (int i = 0; i < n; ++i) {
    const Vec2 p = lane.position(s0 + (s1 - s0) * i / (n - 1), l);
    if (i == 0)
      cairo_move_to(cr, v.px(p.x), v.py(p.y));
    else
      cairo_line_to(cr, v.px(p.x), v.py(p.y));
  }
}

void fill_band(cairo_t* cr, const WorldView& v, const Lane& lane, double l0, double l1) {
  trace_offset(cr, v, lane, l0, 0.0, lane.length());
  const int n = std::max(2, static_cast<int>(std::ceil(lane.length() / kTraceStepM)) + 1);
  for (int i = n - 1; i >= 0; --i) {
    const Vec2 p = lane.position(lane.length() * i / (n - 1), l1);
    cairo_line_to(cr, v.px(p.x), v.py(p.y));
  }
  cairo_close_path(cr);
  cairo_fill(cr);
}

void draw_line(cairo_t* cr, const WorldView& v, const Lane& lane, double l, LineType type) {
  if (type == LineType::kNone) return;
  cairo_set_line_width(cr, std::max(1.0, 0.15 * v.scale));
  if (type == LineType::kContinuousYellow)
    cairo_set_source_rgb(cr, 0.93, 0.71, 0.10);
  else
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
  if (type == LineType::kBroken) {
    // 3 m painted, 3 m gap, as dashes along s.
    for (double s = 0.0; s < lane.length(); s += 6.0) {
      trace_offset(cr, v, lane, l, s, std::min(s + 3.0, lane.length()));
      cairo_stroke(cr);
    }
    return;
  }
  trace_offset(cr, v, lane, l, 0.0, lane.length());
  cairo_stroke(cr);
}

}  // namespace

PictureFrame fit_network(const sim::RoadNetwork& net, int width_px, double margin_m) {
  const sim::Bounds b = net.bounds();
  const double margin = margin_m + sim::RoadNetwork::kSidewalkWidth;
  const double world_w = b.max_x - b.min_x + 2 * margin;
  const double world_h = b.max_y - b.min_y + 2 * margin;
  const double scale = width_px / world_w;
  const int height_px = static_cast<int>(std::ceil(world_h * scale));
  return {WorldView{scale, b.min_x, b.max_y, margin}, width_px, height_px};
}

void finish_png(cairo_surface_t* surface, cairo_t* cr, const std::string& path) {
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write PNG '" + path + "': " + cairo_status_to_string(status));
}

void paint_road_network(cairo_t* cr, const WorldView& v, const sim::RoadNetwork& net) {
  cairo_set_source_rgb(cr, 0.80, 0.80, 0.78);
  for (const sim::Road& r : net.roads()) {
    if (!r.sidewalk_right) continue;
    const Lane& last = r.lanes.back();
    fill_band(cr, v, last, -0.5 * last.width(),
              -0.5 * last.width() - sim::RoadNetwork::kSidewalkWidth);
  }
  cairo_set_source_rgb(cr, 0.93, 0.93, 0.93);
  for (const sim::Road& r : net.roads())
    for (const Lane& lane : r.lanes)
      fill_band(cr, v, lane, -0.5 * lane.width(), 0.5 * lane.width());
  for (const sim::Road& r : net.roads()) {
    for (size_t i = 0; i < r.lanes.size(); ++i) {
      const Lane& lane = r.lanes[i];
      if (i == 0) draw_line(cr, v, lane, 0.5 * lane.width(), lane.left_line);
      draw_line(cr, v, lane, -0.5 * lane.width(), lane.right_line);
    }
  }
  // Static obstacles of the scene (toll booths), dark grey with a black rim.
  std::vector<sim::StaticBox> boxes;
  try {
    boxes = sim::scene_spec(net.name()).static_boxes;
  } catch (const std::exception&) {
    // A network that is not in the catalogue has no static obstacles.
  }
  for (const sim::StaticBox& b : boxes) {
    cairo_save(cr);
    cairo_translate(cr, v.px(b.x), v.py(b.y));
    cairo_rotate(cr, -b.heading);
    cairo_rectangle(cr, -0.5 * b.length * v.scale, -0.5 * b.width * v.scale, b.length * v.scale,
                    b.width * v.scale);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    cairo_restore(cr);
  }
}

}  // namespace copo::render

#include "sim/render/top_down_renderer.h"

#include <cairo.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace copo::render {
namespace {

using sim::Lane;
using sim::LineType;

struct View {
  double scale, min_x, max_y, margin;
  double px(double x) const { return (x - min_x + margin) * scale; }
  double py(double y) const { return (max_y + margin - y) * scale; }
};

// Distinct colours from the golden-angle walk around the hue circle.
void agent_colour(int id, double& r, double& g, double& b) {
  // Hues near red are left out: red marks obstacles.
  const double h = (0.08 + 0.84 * std::fmod(id * 0.618033988749895, 1.0)) * 6.0;
  const double s = 0.65, v = 0.85;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
  }
}

void trace_offset(cairo_t* cr, const View& v, const Lane& lane, double l, double s0, double s1) {
  const int n = std::max(2, static_cast<int>(std::ceil((s1 - s0) / 0.5)) + 1);
  for (int i = 0; i < n; ++i) {
    const Vec2 p = lane.position(s0 + (s1 - s0) * i / (n - 1), l);
    if (i == 0)
      cairo_move_to(cr, v.px(p.x), v.py(p.y));
    else
      cairo_line_to(cr, v.px(p.x), v.py(p.y));
  }
}

void fill_band(cairo_t* cr, const View& v, const Lane& lane, double l0, double l1) {
  trace_offset(cr, v, lane, l0, 0.0, lane.length());
  const int n = std::max(2, static_cast<int>(std::ceil(lane.length() / 0.5)) + 1);
  for (int i = n - 1; i >= 0; --i) {
    const Vec2 p = lane.position(lane.length() * i / (n - 1), l1);
    cairo_line_to(cr, v.px(p.x), v.py(p.y));
  }
  cairo_close_path(cr);
  cairo_fill(cr);
}

void draw_line(cairo_t* cr, const View& v, const Lane& lane, double l, LineType type) {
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

void render_scene_png(const sim::Scene& scene, const std::string& path, const RenderOptions& opt) {
  const sim::RoadNetwork& net = scene.network();
  const sim::Bounds b = net.bounds();
  const double margin = opt.margin_m + sim::RoadNetwork::kSidewalkWidth;
  const double world_w = b.max_x - b.min_x + 2 * margin;
  const double world_h = b.max_y - b.min_y + 2 * margin;
  const double scale = opt.width_px / world_w;
  const int height_px = static_cast<int>(std::ceil(world_h * scale));
  const View v{scale, b.min_x, b.max_y, margin};

  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, opt.width_px, height_px);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // Sidewalks, then the road surface, then lines on top.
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

  std::vector<sim::VehicleView> vehicles;
  scene.vehicles(vehicles);
  for (const sim::VehicleView& veh : vehicles) {
    cairo_save(cr);
    cairo_translate(cr, v.px(veh.x), v.py(veh.y));
    cairo_rotate(cr, -veh.heading);  // image y points down
    const double hl = 0.5 * veh.length * scale, hw = 0.5 * veh.width * scale;
    cairo_rectangle(cr, -hl, -hw, 2 * hl, 2 * hw);
    double r, g, bl;
    if (veh.obstacle)
      r = 0.85, g = 0.1, bl = 0.1;
    else
      agent_colour(veh.id, r, g, bl);
    cairo_set_source_rgb(cr, r, g, bl);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, std::max(1.0, 0.08 * scale));
    cairo_stroke(cr);
    // Windscreen mark at the front so that heading is visible.
    cairo_rectangle(cr, 0.45 * hl, -0.75 * hw, 0.25 * hl, 1.5 * hw);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_fill(cr);
    if (veh.obstacle) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, -hl, -hw);
      cairo_line_to(cr, hl, hw);
      cairo_move_to(cr, -hl, hw);
      cairo_line_to(cr, hl, -hw);
      cairo_stroke(cr);
    }
    cairo_restore(cr);
    if (opt.draw_ids) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, std::max(8.0, 1.6 * scale));
      cairo_move_to(cr, v.px(veh.x) + 2, v.py(veh.y) - 2);
      cairo_show_text(cr, std::to_string(veh.id).c_str());
    }
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_font_size(cr, 14.0);
  cairo_move_to(cr, 10, 20);
  const std::string caption = net.name() + "  step " + std::to_string(scene.episode_step()) +
                              "  alive " + std::to_string(scene.num_alive()) + "  spawned " +
                              std::to_string(scene.agents_spawned());
  cairo_show_text(cr, caption.c_str());

  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write PNG '" + path + "': " + cairo_status_to_string(status));
}

}  // namespace copo::render

#include "sim/render/trajectory_renderer.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "sim/render/road_painter.h"
#include "sim/render/vehicle_painter.h"

namespace copo::render {
namespace {

// The light-to-dark ramp: the oldest positions are pale but still visible on the light grey
// road, the newest dark but still show their hue.
constexpr double kOldestLightness = 0.82;
constexpr double kNewestLightness = 0.25;

double lightness_at(size_t index, size_t count) {
  const double t = count > 1 ? static_cast<double>(index) / (count - 1) : 1.0;
  return kOldestLightness + (kNewestLightness - kOldestLightness) * t;
}

// A thin pale rim keeps overlapping dots (a slow or queued vehicle) apart, so that their number
// still shows the speed.
void fill_dot(cairo_t* cr, double x_px, double y_px, double radius_px, Rgb colour) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x_px, y_px, radius_px, 0.0, 2.0 * std::numbers::pi);
  cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.7);
  cairo_set_line_width(cr, std::max(0.6, 0.25 * radius_px));
  cairo_stroke(cr);
}

// Every vehicle that is an obstacle somewhere in the window, where it was last seen.
std::map<sim::AgentId, sim::VehicleView> last_obstacle_poses(const TrajectoryWindow& w) {
  std::map<sim::AgentId, sim::VehicleView> out;
  for (const auto& snapshot : w.snapshots)
    for (const sim::VehicleView& veh : snapshot)
      if (veh.obstacle) out.insert_or_assign(veh.id, veh);
  return out;
}

// Caption and the light-to-dark key, on a white box so that they stay readable over roads.
void paint_legend(cairo_t* cr, const sim::RoadNetwork& net, const TrajectoryWindow& w, int width_px,
                  double dot_radius_px) {
  // Sized for a 1200 px picture and grown with wider ones, so that it stays legible when the
  // picture is viewed whole.
  const double k = std::max(1.0, width_px / 1200.0);
  const int last_step = w.first_step + static_cast<int>(w.snapshots.size()) - 1;
  const std::string title = net.name() + "  steps " + std::to_string(w.first_step) + "-" +
                            std::to_string(last_step) + "  now = step " +
                            std::to_string(w.first_step + w.centre_index) + " (outlined)";
  const std::string key = "light = past, dark = future";
  cairo_set_font_size(cr, 14.0 * k);
  cairo_text_extents_t title_ext, key_ext;
  cairo_text_extents(cr, title.c_str(), &title_ext);
  cairo_text_extents(cr, key.c_str(), &key_ext);
  const double ramp_dot = std::max(dot_radius_px, 3.0 * k);
  const double ramp_step = 2.5 * ramp_dot;
  const int ramp_dots = 11;
  const double pad = 8 * k, line = 18 * k;
  const double ramp_w = ramp_dots * ramp_step;
  const double box_w = std::max(title_ext.x_advance, ramp_w + pad + key_ext.x_advance) + 2 * pad;
  cairo_rectangle(cr, 4, 4, box_w, 2 * line + 2 * pad - 4);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill(cr);

  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, 4 + pad, 4 + pad + 0.8 * line);
  cairo_show_text(cr, title.c_str());
  // The same ramp as the dots, in one sample hue.
  const double key_hue = 0.6, ramp_y = 4 + pad + 1.5 * line;
  for (int i = 0; i < ramp_dots; ++i)
    fill_dot(cr, 4 + pad + ramp_dot + i * ramp_step, ramp_y, ramp_dot,
             hue_at_lightness(key_hue, lightness_at(i, ramp_dots)));
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, 4 + 2 * pad + ramp_w, ramp_y + 0.35 * 14.0 * k);
  cairo_show_text(cr, key.c_str());
}

}  // namespace

void render_trajectory_png(const sim::RoadNetwork& net, const TrajectoryWindow& w,
                           const std::string& path, const TrajectoryOptions& opt) {
  if (w.snapshots.empty()) throw std::invalid_argument("trajectory window has no snapshots");
  if (w.centre_index < 0 || w.centre_index >= static_cast<int>(w.snapshots.size()))
    throw std::invalid_argument("trajectory centre index " + std::to_string(w.centre_index) +
                                " outside the window of " + std::to_string(w.snapshots.size()) +
                                " snapshots");
  const PictureFrame frame = fit_network(net, opt.width_px, opt.margin_m);
  const WorldView& v = frame.view;
  const double dot_px = std::max(1.0, opt.dot_radius_m * v.scale);

  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, frame.width_px, frame.height_px);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  paint_road_network(cr, v, net);

  // Obstacles under the dots, so that the traffic passing them stays visible.
  for (const auto& [id, veh] : last_obstacle_poses(w)) paint_vehicle_body(cr, v, veh);

  // Oldest step first over all vehicles: where tracks cross, the later passage is on top.
  for (size_t i = 0; i < w.snapshots.size(); ++i) {
    const double lightness = lightness_at(i, w.snapshots.size());
    for (const sim::VehicleView& veh : w.snapshots[i]) {
      if (veh.obstacle) continue;  // standing still: its red body marks it
      fill_dot(cr, v.px(veh.x), v.py(veh.y), dot_px, agent_colour_at_lightness(veh.id, lightness));
    }
  }

  const double centre_lightness = lightness_at(w.centre_index, w.snapshots.size());
  for (const sim::VehicleView& veh : w.snapshots[w.centre_index]) {
    if (veh.obstacle) continue;
    outline_vehicle_body(cr, v, veh, agent_colour_at_lightness(veh.id, centre_lightness - 0.15),
                         std::max(1.0, 0.12 * v.scale));
    if (opt.draw_ids) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, std::max(8.0, 1.6 * v.scale));
      cairo_move_to(cr, v.px(veh.x) + 2, v.py(veh.y) - 2);
      cairo_show_text(cr, std::to_string(veh.id).c_str());
    }
  }
  paint_legend(cr, net, w, frame.width_px, dot_px);

  finish_png(surface, cr, path);
}

}  // namespace copo::render

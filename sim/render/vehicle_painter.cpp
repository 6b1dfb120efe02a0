#include "sim/render/vehicle_painter.h"

#include <algorithm>
#include <cmath>

namespace copo::render {
namespace {

// The colour of hue `h` in [0, 1) with chroma `c`, lifted by `m` on every channel (the common
// core of the HSV and HSL models).
Rgb from_hue_chroma(double h, double c, double m) {
  const double hp = 6.0 * h;
  const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  Rgb rgb{0, 0, 0};
  switch (static_cast<int>(hp) % 6) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
  }
  return {rgb.r + m, rgb.g + m, rgb.b + m};
}

// Moves the origin to the vehicle's centre with x along its heading; the caller restores.
void enter_vehicle_frame(cairo_t* cr, const WorldView& v, const sim::VehicleView& veh) {
  cairo_save(cr);
  cairo_translate(cr, v.px(veh.x), v.py(veh.y));
  cairo_rotate(cr, -veh.heading);  // image y points down
}

}  // namespace

double agent_hue(sim::AgentId id) { return 0.08 + 0.84 * std::fmod(id * 0.618033988749895, 1.0); }

Rgb agent_colour(sim::AgentId id) {
  const double saturation = 0.65, value = 0.85;
  const double chroma = value * saturation;
  return from_hue_chroma(agent_hue(id), chroma, value - chroma);
}

Rgb hue_at_lightness(double hue, double lightness) {
  const double saturation = 0.85;
  const double l = std::clamp(lightness, 0.0, 1.0);
  const double chroma = (1.0 - std::abs(2.0 * l - 1.0)) * saturation;
  return from_hue_chroma(hue, chroma, l - 0.5 * chroma);
}

Rgb agent_colour_at_lightness(sim::AgentId id, double lightness) {
  return hue_at_lightness(agent_hue(id), lightness);
}

void paint_vehicle_body(cairo_t* cr, const WorldView& v, const sim::VehicleView& veh) {
  enter_vehicle_frame(cr, v, veh);
  const double hl = 0.5 * veh.length * v.scale, hw = 0.5 * veh.width * v.scale;
  cairo_rectangle(cr, -hl, -hw, 2 * hl, 2 * hw);
  const Rgb fill = veh.obstacle ? kObstacleRed : agent_colour(veh.id);
  cairo_set_source_rgb(cr, fill.r, fill.g, fill.b);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, std::max(1.0, 0.08 * v.scale));
  cairo_stroke(cr);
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
}

void outline_vehicle_body(cairo_t* cr, const WorldView& v, const sim::VehicleView& veh, Rgb colour,
                          double width_px) {
  enter_vehicle_frame(cr, v, veh);
  const double hl = 0.5 * veh.length * v.scale, hw = 0.5 * veh.width * v.scale;
  cairo_rectangle(cr, -hl, -hw, 2 * hl, 2 * hw);
  cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
  cairo_set_line_width(cr, width_px);
  cairo_stroke(cr);
  cairo_restore(cr);
}

}  // namespace copo::render

#pragma once
// Shared by every picture: how vehicles look. Each agent id has its own hue; red is kept for
// obstacles (crashed / out of road), which are also crossed out.
#include <cairo.h>

#include "sim/render/road_painter.h"
#include "sim/scene.h"

namespace copo::render {

struct Rgb {
  double r, g, b;
};

inline constexpr Rgb kObstacleRed{0.85, 0.1, 0.1};

// Hue in [0, 1) of an agent: a golden-angle walk around the hue circle, so that agents spawned
// one after the other get far-apart hues; hues near red are left out.
double agent_hue(sim::AgentId id);
// The body colour of a live agent in the top-down view.
Rgb agent_colour(sim::AgentId id);
// A strongly saturated colour of `hue` in [0, 1) at a lightness in [0, 1] (0 black, 1 white),
// for light-to-dark ramps.
Rgb hue_at_lightness(double hue, double lightness);
// The agent's hue at a lightness.
Rgb agent_colour_at_lightness(sim::AgentId id, double lightness);

// The vehicle's chassis as a filled rotated rectangle with a dark outline and a windscreen mark
// at the front (so that heading is visible); obstacles red and crossed out.
void paint_vehicle_body(cairo_t* cr, const WorldView& view, const sim::VehicleView& vehicle);
// Only the chassis outline, in `colour`, with a line `width_px` wide.
void outline_vehicle_body(cairo_t* cr, const WorldView& view, const sim::VehicleView& vehicle,
                          Rgb colour, double width_px);

}  // namespace copo::render

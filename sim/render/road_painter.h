#pragma once
// Shared by every picture: the metres-to-pixels frame of a road network, and the painting of its
// sidewalks, road surface and lane lines (dashed for broken, grey for continuous white, yellow for
// the centre line).
#include <cairo.h>

#include <string>

#include "sim/road_network.h"

namespace copo::render {

// Maps world metres (x east, y north) to image pixels (x right, y down).
struct WorldView {
  double scale;  // pixels per metre
  double min_x, max_y, margin;
  double px(double x) const { return (x - min_x + margin) * scale; }
  double py(double y) const { return (max_y + margin - y) * scale; }
};

struct PictureFrame {
  WorldView view;
  int width_px, height_px;
};

// The frame that fits the whole network, its sidewalks and `margin_m` around them into an image
// `width_px` wide (the height follows the network's aspect ratio).
PictureFrame fit_network(const sim::RoadNetwork& net, int width_px, double margin_m);

// Releases the drawing context, writes the surface to `path` and releases it; throws
// std::runtime_error naming the path when the PNG cannot be written.
void finish_png(cairo_surface_t* surface, cairo_t* cr, const std::string& path);

// Sidewalks, then the road surface, then the lane lines on top.
void paint_road_network(cairo_t* cr, const WorldView& view, const sim::RoadNetwork& net);

}  // namespace copo::render

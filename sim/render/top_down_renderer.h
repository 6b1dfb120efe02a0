#pragma once
// Top-down PNG of a scene: white background, grey road surface, lane lines by type (dashed for
// broken, grey for continuous white, yellow for the centre line), sidewalks, and every vehicle as
// a filled rotated rectangle in its own colour; obstacles (crashed / out of road) drawn red
// with a cross.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace copo::render {

struct RenderOptions {
  int width_px = 1200;  // the height follows the scene's aspect ratio
  double margin_m = 6.0;
  bool draw_ids = false;
};

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // row-major, 3 bytes (R, G, B) per pixel
};

// Writes the PNG; throws std::runtime_error naming the path when it cannot be written.
void render_scene_png(const sim::Scene& scene, const std::string& path,
                      const RenderOptions& options = {});
// The same picture in memory (Python's render()).
RgbImage render_scene_rgb(const sim::Scene& scene, const RenderOptions& options = {});

}  // namespace copo::render

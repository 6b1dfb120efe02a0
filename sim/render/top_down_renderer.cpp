#include "sim/render/top_down_renderer.h"

#include <cairo.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "sim/render/road_painter.h"
#include "sim/render/vehicle_painter.h"

namespace copo::render {

namespace {

// Paints the scene onto a new image surface; the caller owns both.
cairo_t* paint_scene(const sim::Scene& scene, const RenderOptions& opt,
                     cairo_surface_t** out_surface) {
  const sim::RoadNetwork& net = scene.network();
  const PictureFrame frame = fit_network(net, opt.width_px, opt.margin_m);
  const WorldView& v = frame.view;

  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, frame.width_px, frame.height_px);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  paint_road_network(cr, v, net);

  std::vector<sim::VehicleView> vehicles;
  scene.vehicles(vehicles);
  for (const sim::VehicleView& veh : vehicles) {
    paint_vehicle_body(cr, v, veh);
    if (opt.draw_ids) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, std::max(8.0, 1.6 * v.scale));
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
  *out_surface = surface;
  return cr;
}

}  // namespace

void render_scene_png(const sim::Scene& scene, const std::string& path, const RenderOptions& opt) {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = paint_scene(scene, opt, &surface);
  finish_png(surface, cr, path);
}

RgbImage render_scene_rgb(const sim::Scene& scene, const RenderOptions& opt) {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = paint_scene(scene, opt, &surface);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  RgbImage img;
  img.width = cairo_image_surface_get_width(surface);
  img.height = cairo_image_surface_get_height(surface);
  img.pixels.resize(static_cast<size_t>(img.width) * img.height * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < img.height; ++y) {
    // ARGB32 is a native-endian 32-bit word per pixel; the picture is opaque.
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    uint8_t* out = img.pixels.data() + static_cast<size_t>(y) * img.width * 3;
    for (int x = 0; x < img.width; ++x) {
      out[3 * x] = static_cast<uint8_t>(row[x] >> 16);
      out[3 * x + 1] = static_cast<uint8_t>(row[x] >> 8);
      out[3 * x + 2] = static_cast<uint8_t>(row[x]);
    }
  }
  cairo_surface_destroy(surface);
  return img;
}

}  // namespace copo::render

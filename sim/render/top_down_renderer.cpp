#include "sim/render/top_down_renderer.h"

#include <cairo.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "sim/render/road_painter.h"
#include "sim/render/vehicle_painter.h"

namespace copo::render {

void render_scene_png(const sim::Scene& scene, const std::string& path, const RenderOptions& opt) {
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

  finish_png(surface, cr, path);
}

}  // namespace copo::render

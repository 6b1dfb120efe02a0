# Pictures live outside the simulation core: this library only reads a scene's state.
add_library(copo_render_lib STATIC
  road_painter.cpp
  vehicle_painter.cpp
  top_down_renderer.cpp
  trajectory_renderer.cpp
  video_writer.cpp
  render_session.cpp
)
target_include_directories(copo_render_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_render_lib PUBLIC copo_sim PRIVATE PkgConfig::CAIRO)
# The copo_render tool is built in learner/: it can also drive the agents with a trained policy.

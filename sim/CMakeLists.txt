# The simulation core: no rendering, networking or learning in here.
add_library(copo_sim STATIC
  lane.cpp
  road_network.cpp
  roundabout.cpp
  intersection.cpp
  corridor.cpp
  bottleneck.cpp
  tollgate.cpp
  parking_lot.cpp
  line_detector.cpp
  scene_catalog.cpp
  scene_config.cpp
  scene_section.cpp
  physics_world.cpp
  lidar.cpp
  scene.cpp
  scene_observation.cpp
  route_follower.cpp
  idm_driver.cpp
)
target_include_directories(copo_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_sim PUBLIC copo_common copo_config PRIVATE PkgConfig::BULLET)

add_subdirectory(render)

# The simulation core: no rendering, networking or learning in here.
add_library(copo_sim_core STATIC
  lane.cpp
  road_network.cpp
  line_detector.cpp
  sidewalks.cpp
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
target_include_directories(copo_sim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_sim_core PUBLIC copo_common copo_config PRIVATE PkgConfig::BULLET)

# The scene plug-ins: each file registers its scene from a static initialiser, so the archive is
# linked whole (nothing else references those objects). A new scene is a new file here.
file(GLOB COPO_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.cpp)
add_library(copo_scenes STATIC ${COPO_SCENE_SOURCES})
target_link_libraries(copo_scenes PUBLIC copo_sim_core)

# What every user of the simulator links: the core and all registered scenes.
add_library(copo_sim INTERFACE)
target_link_libraries(copo_sim INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,copo_scenes>" copo_sim_core)

add_subdirectory(render)
add_subdirectory(replay)

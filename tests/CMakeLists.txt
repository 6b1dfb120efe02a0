add_executable(copo_sim_tests
  lane_test.cpp
  road_network_test.cpp
  lidar_test.cpp
  scene_conformance_test.cpp
  scene_behaviour_test.cpp
  config_test.cpp
  random_test.cpp
)
target_link_libraries(copo_sim_tests PRIVATE copo_sim copo_common GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(copo_sim_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(bench)

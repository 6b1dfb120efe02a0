add_library(copo_common STATIC logging.cpp)
target_include_directories(copo_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_common PUBLIC spdlog::spdlog Eigen3::Eigen)


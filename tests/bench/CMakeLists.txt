add_executable(copo_sim_bench copo_sim_bench.cpp)
target_link_libraries(copo_sim_bench PRIVATE copo_sim copo_common CLI11::CLI11)

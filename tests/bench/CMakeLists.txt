add_executable(copo_sim_bench copo_sim_bench.cpp)
target_link_libraries(copo_sim_bench PRIVATE copo_sim copo_common CLI11::CLI11)

add_executable(copo_learner_bench copo_learner_bench.cpp)
target_link_libraries(copo_learner_bench PRIVATE copo_learner_core CLI11::CLI11)

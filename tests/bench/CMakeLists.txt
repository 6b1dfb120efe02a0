add_executable(copo_sim_bench copo_sim_bench.cpp)
target_link_libraries(copo_sim_bench PRIVATE copo_sim copo_common CLI11::CLI11)

add_executable(copo_learner_bench copo_learner_bench.cpp)
target_link_libraries(copo_learner_bench PRIVATE copo_learner_core CLI11::CLI11)

# Actor -> learner transport vs bare Fast DDS, and weights latency (spawns its own senders).
add_executable(copo_transport_bench copo_transport_bench.cpp)
target_link_libraries(copo_transport_bench PRIVATE copo_wire copo_learner_core copo_dds CLI11::CLI11)

# Where each respawn rule puts new vehicles, per scene (prints JSON).
add_executable(copo_spawn_histogram spawn_histogram.cpp)
target_link_libraries(copo_spawn_histogram PRIVATE copo_sim copo_common CLI11::CLI11)

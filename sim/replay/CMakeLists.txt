# The trace replay against MetaDrive 0.2.5 (tests/fidelity): reads the shared trace format,
# replays it in our scenes and measures the differences. Only the simulator below it.
find_package(ZLIB REQUIRED)  # gzipped traces
add_library(copo_replay_lib STATIC metadrive_trace.cpp trace_replay.cpp geometry_dump.cpp)
target_link_libraries(copo_replay_lib PUBLIC copo_sim PRIVATE ZLIB::ZLIB)
add_executable(copo_replay copo_replay_main.cpp)
target_link_libraries(copo_replay PRIVATE copo_replay_lib CLI11::CLI11)

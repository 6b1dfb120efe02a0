# The simulator actor process (Fast DDS).
add_executable(copo_actor copo_actor_main.cpp)
target_link_libraries(copo_actor PRIVATE copo_heartbeat CLI11::CLI11)

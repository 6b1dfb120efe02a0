# The actor side and what the learner shares with it (README "Layout"):
#   copo_rl       the experiment config, rollouts, the sampler, neighbourhood rewards, evaluation
#                 episodes (sim + common; no trainer, losses or checkpoints)
#   copo_wire     the DDS wire format of fragments and policies
#   copo_heartbeat heartbeats and peer liveness
add_library(copo_rl STATIC train_config.cpp experiment_config.cpp config_flags.cpp rollout.cpp
                           sampler.cpp neighbourhood_reward.cpp policy_driver.cpp evaluation.cpp)
target_include_directories(copo_rl PUBLIC ${PROJECT_SOURCE_DIR})
find_package(OpenMP REQUIRED)
target_link_libraries(copo_rl PUBLIC copo_common copo_sim copo_proto copo_config CLI11::CLI11
                                     Eigen3::Eigen OpenMP::OpenMP_CXX)

add_library(copo_wire STATIC wire_format.cpp)
target_link_libraries(copo_wire PUBLIC copo_rl copo_idl)

add_library(copo_heartbeat STATIC heartbeat.cpp run_endpoint.cpp)
target_link_libraries(copo_heartbeat PUBLIC copo_idl copo_dds)

# The actor runtime (actor/actor_runtime.h).
add_library(copo_actor_runtime STATIC actor_runtime.cpp)
target_link_libraries(copo_actor_runtime PUBLIC copo_rl copo_wire copo_heartbeat)

# The simulator actor process (Fast DDS).
add_executable(copo_actor copo_actor_main.cpp)
target_link_libraries(copo_actor PRIVATE copo_actor_runtime CLI11::CLI11)

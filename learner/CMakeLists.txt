# The learner core: PPO / CoPO losses, advantages, sampling and the single-process trainer.
add_library(copo_learner_core STATIC train_config.cpp experiment_config.cpp checkpoint.cpp rollout.cpp sampler.cpp neighbourhood_reward.cpp copo_trainer.cpp network_backend.cpp progress_log.cpp evaluation.cpp progress_curves.cpp eval_protocols.cpp)
target_include_directories(copo_learner_core PUBLIC ${PROJECT_SOURCE_DIR})
# OpenMP lets Eigen run the GEMMs on several threads (Eigen::setNbThreads).
find_package(OpenMP REQUIRED)
target_link_libraries(copo_learner_core PUBLIC copo_common copo_sim copo_proto Eigen3::Eigen OpenMP::OpenMP_CXX)

# Conversions to and from the DDS wire types.
add_library(copo_wire STATIC wire_format.cpp fragment_gate.cpp)
target_link_libraries(copo_wire PUBLIC copo_learner_core copo_idl)

# Heartbeats and peer liveness of a distributed run.
add_library(copo_heartbeat STATIC heartbeat.cpp)
target_link_libraries(copo_heartbeat PUBLIC copo_wire copo_dds)

add_executable(copo_train copo_train_main.cpp)
target_link_libraries(copo_train PRIVATE copo_learner_core CLI11::CLI11)

add_executable(copo_learner copo_learner_main.cpp)
target_link_libraries(copo_learner PRIVATE copo_heartbeat CLI11::CLI11)

# Evaluation of trained populations (success, crash, ... per episode; mixed with IDM vehicles).
add_executable(copo_eval copo_eval_main.cpp)
target_link_libraries(copo_eval PRIVATE copo_learner_core copo_render_lib CLI11::CLI11)

# Learning curves (PNG) from progress.csv files.
add_executable(copo_plot copo_plot_main.cpp)
target_link_libraries(copo_plot PRIVATE copo_learner_core PkgConfig::CAIRO CLI11::CLI11)

# The learner core: PPO / CoPO losses, advantages, sampling and the single-process trainer.
# The learner: CoPO / IPO updates, checkpoints and exports, the run directory's outputs
# (actor/CMakeLists.txt has what it shares with the actors).
add_library(copo_learner_core STATIC copo_trainer.cpp network_backend.cpp task_worker.cpp checkpoint.cpp
                                     policy_export.cpp weights_import.cpp progress_log.cpp
                                     ends_log.cpp
                                     eval_protocols.cpp run_output.cpp local_trainer.cpp)
target_include_directories(copo_learner_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(OpenMP REQUIRED)
target_link_libraries(copo_learner_core PUBLIC copo_rl copo_curves Eigen3::Eigen OpenMP::OpenMP_CXX)

add_library(copo_gate STATIC fragment_gate.cpp batch_assembler.cpp)
target_link_libraries(copo_gate PUBLIC copo_wire)

# The learner runtime (learner/learner_runtime.h).
add_library(copo_learner_runtime STATIC learner_runtime.cpp)
target_link_libraries(copo_learner_runtime PUBLIC copo_learner_core copo_gate copo_heartbeat)

add_executable(copo_train copo_train_main.cpp)
target_link_libraries(copo_train PRIVATE copo_learner_core CLI11::CLI11)

add_executable(copo_learner copo_learner_main.cpp)
target_link_libraries(copo_learner PRIVATE copo_learner_runtime CLI11::CLI11)

# copo_monitor: a read-only view of a run from its heartbeats (learner/run_monitor.h); no trainer.
add_library(copo_run_monitor STATIC run_monitor.cpp)
target_include_directories(copo_run_monitor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_run_monitor PUBLIC copo_idl copo_dds)
add_executable(copo_monitor copo_monitor_main.cpp monitor_options.cpp)
target_link_libraries(copo_monitor PRIVATE copo_run_monitor copo_common CLI11::CLI11)

# Evaluation of trained populations (success, crash, ... per episode; mixed with IDM vehicles).
add_library(copo_population_eval STATIC population_eval.cpp)
target_link_libraries(copo_population_eval PUBLIC copo_learner_core copo_render_lib)

add_executable(copo_eval copo_eval_main.cpp eval_options.cpp)
target_link_libraries(copo_eval PRIVATE copo_population_eval CLI11::CLI11)
add_executable(copo_render copo_render_main.cpp)
target_link_libraries(copo_render PRIVATE copo_population_eval CLI11::CLI11)

add_executable(copo_export copo_export_main.cpp export_options.cpp export_files.cpp)
target_link_libraries(copo_export PRIVATE copo_learner_core CLI11::CLI11)

# Learning curves from progress.csv files (no simulator), and their charts (PNG).
add_library(copo_curves STATIC progress_curves.cpp)
target_include_directories(copo_curves PUBLIC ${PROJECT_SOURCE_DIR})
add_library(copo_chart STATIC curve_chart.cpp)
target_link_libraries(copo_chart PUBLIC copo_curves PRIVATE PkgConfig::CAIRO)
add_executable(copo_plot copo_plot_main.cpp)
target_link_libraries(copo_plot PRIVATE copo_chart CLI11::CLI11)

if(COPO_PYTHON)
  add_subdirectory(python)
endif()

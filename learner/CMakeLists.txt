# The learner core: PPO / CoPO losses, advantages and (later) the trainer. Header-only so far.
add_library(copo_learner INTERFACE)
target_include_directories(copo_learner INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_learner INTERFACE copo_common Eigen3::Eigen)

add_executable(copo_sim_tests
  lane_test.cpp
  road_network_test.cpp
  lidar_test.cpp
  line_detector_test.cpp
  sidewalks_test.cpp
  scene_conformance_test.cpp
  scene_behaviour_test.cpp
  corridor_scenes_test.cpp
  parking_lot_test.cpp
  idm_driver_test.cpp
  scene_plugin_test.cpp
  config_test.cpp
  random_test.cpp
)
target_link_libraries(copo_sim_tests PRIVATE copo_sim copo_common GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(copo_sim_tests DISCOVERY_TIMEOUT 60)

add_executable(copo_learner_tests
  nn_test.cpp
  nn_inference_test.cpp
  dnnl_mlp_test.cpp
  network_backend_test.cpp
  progress_log_test.cpp
  neighbourhood_reward_test.cpp
  ppo_losses_test.cpp
  gae_test.cpp
  copo_trainer_test.cpp
  experiment_config_test.cpp
  checkpoint_test.cpp
  baselines_test.cpp
  evaluation_test.cpp
  eval_protocols_test.cpp
  sampler_test.cpp
  send_credit_test.cpp
  link_watch_test.cpp
  config_schema_test.cpp
  policy_export_test.cpp
)
target_compile_definitions(copo_learner_tests PRIVATE COPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(copo_learner_tests PRIVATE copo_learner_core GTest::gtest_main)
gtest_discover_tests(copo_learner_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(bench)

add_test(NAME tools_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_smoke_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(tools_smoke PROPERTIES TIMEOUT 120)

add_executable(copo_wire_tests wire_format_test.cpp batch_assembler_test.cpp)
target_link_libraries(copo_wire_tests PRIVATE copo_wire copo_gate copo_learner_core GTest::gtest_main)
gtest_discover_tests(copo_wire_tests DISCOVERY_TIMEOUT 60)

add_executable(copo_dds_tests dds_loopback_test.cpp dds_interface_test.cpp shm_space_unit_test.cpp)
target_link_libraries(copo_dds_tests PRIVATE copo_heartbeat copo_wire copo_learner_core GTest::gtest_main)
target_compile_definitions(copo_dds_tests PRIVATE COPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# DDS tests run one at a time: concurrent participants on one machine compete for the same
# shared-memory ports and CPU, and a loaded machine made them flaky.
gtest_discover_tests(copo_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 90 RUN_SERIAL TRUE)

# Learning test: minutes long, so labelled "long" and left out of the default test command
# (run it with: ctest --test-dir build -L long --output-on-failure).
add_executable(copo_learning_tests learning_test.cpp)
target_link_libraries(copo_learning_tests PRIVATE copo_learner_core GTest::gtest_main)
add_test(NAME learning COMMAND copo_learning_tests)
set_tests_properties(learning PROPERTIES LABELS long TIMEOUT 1800)

# Distributed runs: separate learner and actor processes on private DDS domains, one at a time.
foreach(t train_loopback sync_reproduce train_script config_cli fault)
  add_test(NAME ${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(${t} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
# Needs root for network namespaces; reports SKIPPED (exit 77) otherwise.
add_test(NAME multihost COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(multihost PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# The ss part runs anywhere; the other-namespace part needs root, else SKIPPED (77).
add_test(NAME closed_local COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/closed_local_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(closed_local PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# Needs root for mount namespaces (a private tmpfs at /dev/shm); SKIPPED (77) otherwise.
add_test(NAME shm_space COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shm_space_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(shm_space PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# copo_monitor: its view model from synthetic heartbeats, and live runs watched read-only (plain,
# and under DDS Security with the monitor identity).
add_executable(copo_monitor_tests run_monitor_test.cpp)
target_link_libraries(copo_monitor_tests PRIVATE copo_run_monitor GTest::gtest_main)
gtest_discover_tests(copo_monitor_tests DISCOVERY_TIMEOUT 60)
add_test(NAME monitor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/monitor_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(monitor PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# The transport benchmark runs (tiny sizes): it measures, this only checks that it works.
add_test(NAME transport_bench_smoke COMMAND ${PROJECT_BINARY_DIR}/tests/bench/copo_transport_bench --json --senders 2 --fragments 4 --repeats 1 --rounds 5 --agents 10 --fragment-length 50)
set_tests_properties(transport_bench_smoke PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "\"ratio_to_bare\": [0-9.]+")
add_test(NAME sweep_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_report_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(sweep_report PROPERTIES TIMEOUT 600)
add_test(NAME campaign_estimate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_estimate_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_estimate PROPERTIES TIMEOUT 60)
add_test(NAME campaign_bursts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_bursts_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_bursts PROPERTIES TIMEOUT 60)
# RUN_SERIAL: its lane trains on one core for up to a few minutes.
add_test(NAME campaign_lanes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_lanes_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(campaign_lanes PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
add_test(NAME authors_import COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/authors_import_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(authors_import PROPERTIES TIMEOUT 120)

# A hostile peer for tests/hostile_test.sh: malformed and forged fragments.
add_executable(copo_inject copo_inject.cpp)
target_link_libraries(copo_inject PRIVATE copo_heartbeat copo_wire CLI11::CLI11)
# The fault tests' cleanup: the dead files of one domain (tests leave /dev/shm as they found it).
add_executable(copo_shm_clean copo_shm_clean.cpp)
target_link_libraries(copo_shm_clean PRIVATE copo_dds CLI11::CLI11)
add_test(NAME hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(hostile PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# DDS Security: deploy/security/make_certs.sh, a secured run, intruders with no / foreign / actor
# credentials.
add_test(NAME secure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(secure PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# Actors restarting under a running learner, with full fragment accounting: 10 minutes (label
# long, `ctest -L long -R churn`), and a 40 s version in the default run.
add_test(NAME churn COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/churn_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} 600 60)
set_tests_properties(churn PROPERTIES LABELS long TIMEOUT 900 RUN_SERIAL TRUE)
add_test(NAME churn_short COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/churn_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} 40 10)
set_tests_properties(churn_short PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Fuzz targets (tests/fuzz): a DDS fragment's bytes, experiment config text, checkpoint bytes.
# Built with clang and COPO_FUZZ=ON they are libFuzzer binaries (deploy/fuzz.sh runs them);
# otherwise a small driver replays the committed corpus through them (tests fuzz_corpus_*).
foreach(t fragment config checkpoint)
  add_executable(copo_fuzz_${t} fuzz/fuzz_${t}.cpp)
  target_link_libraries(copo_fuzz_${t} PRIVATE copo_wire copo_gate copo_learner_core)
  if(COPO_FUZZ)
    target_link_options(copo_fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(copo_fuzz_${t} PRIVATE fuzz/replay_main.cpp)
    add_test(NAME fuzz_corpus_${t} COMMAND copo_fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${t})
  endif()
endforeach()
add_executable(copo_fuzz_seeds fuzz/make_seeds.cpp)
target_link_libraries(copo_fuzz_seeds PRIVATE copo_wire copo_learner_core)

# The Python package (learner/python): pytest through ctest, against the built package.
if(COPO_PYTHON)
  add_test(NAME python COMMAND ${COPO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                               ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;COPO_BUILD_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1")
endif()
# An actor the learner does not hear reconnects as a new incarnation (actor/link_watch.h).
add_test(NAME link_watch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/link_watch_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(link_watch PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
add_subdirectory(fidelity)
# The campaign tables' statistics (Welch's degrees of freedom, Student's t p values).
add_test(NAME campaign_stats COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_stats_test.py)
# Slurm for real on this machine (deploy/slurm/): skipped (77) without root or the packages.
add_test(NAME slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh)
set_tests_properties(slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE
                     ENVIRONMENT "COPO_BUILD_DIR=${PROJECT_BINARY_DIR}")
# The include rules between the top-level folders (common -> sim -> idl -> actor -> learner: no
# include points up a floor; sim/ includes nothing of DDS or learning).
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES TIMEOUT 60)

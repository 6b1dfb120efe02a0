# The differential harness against MetaDrive 0.2.5: our scenes replay traces recorded there
# (tests/data/metadrive, re-recorded by record/record_all.sh) and are held to the thresholds of
# check_replay.py and geometry_check.py. No MetaDrive needed here.
set(FIDELITY_DATA ${PROJECT_SOURCE_DIR}/tests/data/metadrive)
set(FIDELITY_PY ${COPO_PYTHON_EXECUTABLE})
if(NOT FIDELITY_PY)
  set(FIDELITY_PY /usr/bin/python3)
endif()
# Gaps the harness has found and not yet closed (docs/fidelity.md lists them with their causes):
# labelled fidelity_gap, which the README's test command leaves out, so that they stay visible
# (ctest -L fidelity_gap) without failing every build.
set(FIDELITY_GAPS)  # none open

add_test(NAME fidelity_dynamics
         COMMAND ${FIDELITY_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_replay.py
                 --copo-replay $<TARGET_FILE:copo_replay> --scene intersection --check dynamics
                 ${FIDELITY_DATA}/dynamics/intersection_accel40_coast.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_accel60_brake.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_const_-0.3_0.5.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_const_0.3_0.5.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_const_0_0.5.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_const_0_1.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_const_1_0.3.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_random_seed1.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_sine50_t0.6.csv.gz
                 ${FIDELITY_DATA}/dynamics/intersection_throttle_ramp.csv.gz
                 ${FIDELITY_DATA}/dynamics/roundabout_const_0_1.csv.gz
                 ${FIDELITY_DATA}/dynamics/roundabout_sine50_t0.6.csv.gz)
foreach(scene intersection roundabout tollgate bottleneck parking_lot)
  set(md ${scene})
  if(scene STREQUAL "parking_lot")
    set(md parkinglot)
  endif()
  foreach(check obs endings)
    set(kind observations)
    set(extra)
    if(check STREQUAL "endings")
      set(kind endings)
    elseif(scene STREQUAL "roundabout" OR scene STREQUAL "bottleneck")
      # Where each spawn road's destinations share their first two roads, the replay's
      # inferred destination gives MetaDrive's navigation at step 0 (check_replay.py).
      set(extra --navigation)
    endif()
    add_test(NAME fidelity_${check}_${scene}
             COMMAND ${FIDELITY_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_replay.py
                     --copo-replay $<TARGET_FILE:copo_replay> --scene ${scene} --check ${kind}
                     ${extra} ${FIDELITY_DATA}/multiagent/${md}_seed0.csv.gz
                     ${FIDELITY_DATA}/multiagent/${md}_seed1.csv.gz)
  endforeach()
  add_test(NAME fidelity_geometry_${scene}
           COMMAND ${FIDELITY_PY} ${CMAKE_CURRENT_SOURCE_DIR}/geometry_check.py
                   --copo-replay $<TARGET_FILE:copo_replay> --scene ${scene} --check
                   --metadrive ${FIDELITY_DATA}/geometry/${md}.json.gz)
endforeach()
# A trained policy's drive in MetaDrive (our roundabout_copo_s0 export, episode seed 1000, 240
# steps): its traffic has what random actions never reach, arrivals and crashes into vehicles
# standing after their own crash.
add_test(NAME fidelity_drive_roundabout
         COMMAND ${FIDELITY_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_replay.py
                 --copo-replay $<TARGET_FILE:copo_replay> --scene roundabout --check drive
                 ${FIDELITY_DATA}/drive/roundabout_copo_s0_seed1000_240.csv.gz)
# The drive of a Bottleneck policy trained on road network version 2 (episode seed 1000, 200
# steps): its agents meet the yellow line and the westward destination road (version 3's rules;
# on version 2 its done_agreement is 0.30).
add_test(NAME fidelity_drive_bottleneck
         COMMAND ${FIDELITY_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_replay.py
                 --copo-replay $<TARGET_FILE:copo_replay> --scene bottleneck --check drive
                 ${FIDELITY_DATA}/drive/bottleneck_copo_network2_s0_seed1000_200.csv.gz)
get_property(fidelity_tests DIRECTORY PROPERTY TESTS)
foreach(t ${fidelity_tests})
  list(FIND FIDELITY_GAPS ${t} gap)
  if(gap GREATER -1)
    set_tests_properties(${t} PROPERTIES LABELS "fidelity;fidelity_gap")
  else()
    set_tests_properties(${t} PROPERTIES LABELS fidelity)
  endif()
endforeach()

# The authors' released policies (exports of tests/fidelity/authors_policies.sh) evaluated in our
# scenes against MetaDrive's evaluation of them: 20 episodes each, about a minute.
add_test(NAME fidelity_authors_policies
         COMMAND ${FIDELITY_PY} ${CMAKE_CURRENT_SOURCE_DIR}/authors_check.py
                 --copo-eval $<TARGET_FILE:copo_eval> --exports ${PROJECT_SOURCE_DIR}/tests/data/authors
                 --metadrive ${FIDELITY_DATA}/authors_policies_in_metadrive.csv
                 --set road_network_version=3 --episodes 40)
set_tests_properties(fidelity_authors_policies PROPERTIES LABELS "fidelity;long" TIMEOUT 900)

# DDS wire types, generated from copo.idl by fastddsgen at build time (Fast DDS 2.x API).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(COPO_IDL_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen/idl)
set(COPO_IDL_OUT ${COPO_IDL_GEN}/copo.h ${COPO_IDL_GEN}/copo.cxx ${COPO_IDL_GEN}/copoPubSubTypes.h
                 ${COPO_IDL_GEN}/copoPubSubTypes.cxx)
# -replace: without it fastddsgen keeps stale files and still exits 0.
add_custom_command(
  OUTPUT ${COPO_IDL_OUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${COPO_IDL_GEN} ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp
  COMMAND ${FASTDDSGEN} -replace -cs -d ${COPO_IDL_GEN} -t ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp
          ${CMAKE_CURRENT_SOURCE_DIR}/copo.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/copo.idl
  COMMENT "fastddsgen copo.idl")
add_library(copo_idl STATIC ${COPO_IDL_GEN}/copo.cxx ${COPO_IDL_GEN}/copoPubSubTypes.cxx)
target_include_directories(copo_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(copo_idl PUBLIC fastcdr fastrtps)
target_compile_options(copo_idl PRIVATE -w)  # generated code

# The process-wide DDS participant, transports and QoS (used by actors and the learner).
add_library(copo_dds STATIC ${PROJECT_SOURCE_DIR}/common/dds/dds_node.cpp
                     ${PROJECT_SOURCE_DIR}/common/dds/shm_space.cpp)
target_include_directories(copo_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_dds PUBLIC fastrtps fastcdr spdlog::spdlog)

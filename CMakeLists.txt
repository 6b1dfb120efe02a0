cmake_minimum_required(VERSION 3.22)
project(copo_sdp LANGUAGES CXX VERSION 0.1.0)

# Release by default: the simulator's speed targets are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COPO_NATIVE "Compile with -march=native (binaries then only run on this CPU kind)" OFF)
option(COPO_BUILD_TESTS "Build the GoogleTest suites and benchmarks" ON)
# The Python package (learner/python): a pybind11 module that links the static libraries, so
# they are compiled position-independent.
option(COPO_PYTHON "Build the Python package copo_sdp (build/python)" ON)
set(COPO_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "The Python the package is built and tested for (Debian's, which sees numpy and pytest)")
if(COPO_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # -fPIC alone lets every global function be interposed, which stops GCC from inlining them:
  # copo_sim_bench ran 30 % slower. Nothing here relies on interposition.
  add_compile_options(-fno-semantic-interposition)
endif()

add_compile_options(-Wall -Wextra)
# Let Eigen keep its GEMM blocking buffers (up to 1 MB) on the stack, so that actor inference
# (Mlp::infer) runs without heap allocation; the same value everywhere keeps ODR intact.
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=1048576)
if(COPO_NATIVE)
  add_compile_options(-march=native)
endif()
# Sanitizers (CMakePresets.json "asan", "tsan"; deploy/sanitize.sh): "address,undefined" or
# "thread". Every target is instrumented; the Debian libraries are not.
set(COPO_SANITIZE "" CACHE STRING "address,undefined | thread (empty: none)")
# libFuzzer builds (deploy/fuzz.sh, clang only): coverage instrumentation everywhere.
option(COPO_FUZZ "Build tests/fuzz as libFuzzer targets (clang)" OFF)
if(COPO_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(COPO_SANITIZE)
  add_compile_options(-fsanitize=${COPO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${COPO_SANITIZE})
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_subdirectory(common)

# Protobuf schemas (experiment configs, checkpoints). Generated here, at the top level, so that
# the generated headers sit at build/common/proto/*.pb.h as their import paths say.
find_package(Protobuf 3.21 REQUIRED)
add_library(copo_proto STATIC common/proto/experiment.proto common/proto/checkpoint.proto
            common/proto/policy_export.proto)
target_link_libraries(copo_proto PUBLIC protobuf::libprotobuf)
target_include_directories(copo_proto PUBLIC ${PROJECT_BINARY_DIR})
protobuf_generate(TARGET copo_proto IMPORT_DIRS ${PROJECT_SOURCE_DIR} PROTOC_OUT_DIR ${PROJECT_BINARY_DIR})
add_subdirectory(sim)
add_subdirectory(learner)
add_subdirectory(idl)
add_subdirectory(actor)

if(COPO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()

# The Python package copo_sdp: the pybind11 module _core plus the pure-Python API, assembled in
# build/python/copo_sdp (PYTHONPATH=build/python). Built for one named interpreter,
# COPO_PYTHON_EXECUTABLE (default Debian's /usr/bin/python3: a pyenv python3 first on PATH does
# not see Debian's numpy, pybind11 and pytest).
execute_process(
  COMMAND ${COPO_PYTHON_EXECUTABLE} -c "import numpy, pybind11; print(pybind11.get_cmake_dir())"
  OUTPUT_VARIABLE COPO_PYBIND11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_VARIABLE COPO_PY_ERROR RESULT_VARIABLE COPO_PY_RC)
if(NOT COPO_PY_RC EQUAL 0)
  message(FATAL_ERROR
    "COPO_PYTHON: ${COPO_PYTHON_EXECUTABLE} cannot import numpy and pybind11 (${COPO_PY_ERROR}). "
    "Install python3-numpy python3-pybind11 (deploy/bootstrap.sh does), point "
    "-DCOPO_PYTHON_EXECUTABLE at an interpreter that has them, or configure with -DCOPO_PYTHON=OFF.")
endif()
set(PYTHON_EXECUTABLE ${COPO_PYTHON_EXECUTABLE})
find_package(pybind11 CONFIG REQUIRED PATHS ${COPO_PYBIND11_DIR} NO_DEFAULT_PATH)

set(COPO_PY_PACKAGE ${PROJECT_BINARY_DIR}/python/copo_sdp)
pybind11_add_module(copo_sdp_core module.cpp vector_env.cpp)
set_target_properties(copo_sdp_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${COPO_PY_PACKAGE})
find_package(OpenMP REQUIRED)
target_link_libraries(copo_sdp_core PRIVATE copo_population_eval OpenMP::OpenMP_CXX)
target_include_directories(copo_sdp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The pure-Python files, copied next to the module on every build.
file(GLOB COPO_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/copo_sdp/*.py)
foreach(f ${COPO_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${COPO_PY_PACKAGE}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f}
                     ${COPO_PY_PACKAGE}/${name} DEPENDS ${f})
  list(APPEND COPO_PY_COPIES ${COPO_PY_PACKAGE}/${name})
endforeach()
add_custom_target(copo_sdp ALL DEPENDS ${COPO_PY_COPIES} copo_sdp_core)

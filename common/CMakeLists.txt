# oneDNN (Debian's libdnnl-dev) runs the learner's matrix products: its matmul primitive picks
# AMX, AVX512-BF16, AVX-512 or AVX2 kernels at run time, so a portable build still gets them.
# (Its CMake package wants the OpenCL headers, which a CPU build does not need: found by hand.)
find_library(DNNL_LIBRARY dnnl REQUIRED)
find_path(DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp REQUIRED)
find_package(OpenMP REQUIRED)
add_library(copo_common STATIC logging.cpp framed_file.cpp nn/dnnl_gemm.cpp nn/dnnl_mlp.cpp nn/vector_kernels.cpp nn/adam_kernel.cpp)
target_include_directories(copo_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_common PUBLIC spdlog::spdlog Eigen3::Eigen PRIVATE ${DNNL_LIBRARY} OpenMP::OpenMP_CXX)
target_include_directories(copo_common PRIVATE ${DNNL_INCLUDE_DIR})
# No contraction into FMA: every clone of the kernels (AVX-512, AVX2, baseline) rounds alike.
# No errno from sqrt: the loops vectorise (sqrt of a negative cannot occur in them).
set_source_files_properties(nn/vector_kernels.cpp nn/adam_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")

# Settings parsed against the config protos' descriptors (--set in every tool).
add_library(copo_config STATIC config/proto_fields.cpp)
target_include_directories(copo_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(copo_config PUBLIC copo_proto)

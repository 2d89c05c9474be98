# ThreadSanitizer for our OpenMP loops (docs/reliability.md, "Threads"). A project of
# its own, built with clang by `scripts/setup.sh tsan`: clang's OpenMP runtime (LLVM's libomp)
# reports its barriers to TSan through the Archer tool, which GCC's libgomp cannot. It compiles
# the tests of the modules whose loops run in parallel without PCL (depth noise, depth filters),
# and the remote backend's threads, with only their sources, so the build takes about a minute.
cmake_minimum_required(VERSION 3.18)
project(restock_tsan CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the TSan tests need clang (libomp and Archer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
get_filename_component(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(ZLIB REQUIRED)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(SOURCES
  tests/core/geometry/depth_filters_test.cpp core/geometry/depth_filters.cpp
  tests/sim/sensors/depth_noise_test.cpp sim/sensors/depth_noise.cpp
  # the remote backend's monitor thread beside its control thread, against a fake cell and the proxy
  tests/core/backend/remote_backend_test.cpp core/backend/remote_backend.cpp core/backend/robot_backend.cpp
  core/backend/simple_message.cpp core/backend/sensor_link.cpp core/backend/tcp_link.cpp core/backend/link_proxy.cpp
  # what those two use
  core/geometry/camera.cpp core/geometry/mesh.cpp core/geometry/pose.cpp core/common/expected.cpp
  core/common/file_bytes.cpp core/common/printable.cpp core/common/yaml_fields.cpp
  core/catalog/product_catalog.cpp core/catalog/product_shape.cpp core/catalog/product_symmetry.cpp
  tests/build_paths.cpp)
list(TRANSFORM SOURCES PREPEND "${ROOT}/")
add_executable(omp_tsan ${SOURCES})
target_include_directories(omp_tsan PRIVATE ${ROOT})
set_source_files_properties(${ROOT}/tests/build_paths.cpp PROPERTIES COMPILE_DEFINITIONS RESTOCK_SOURCE_DIR="${ROOT}")
target_compile_options(omp_tsan PRIVATE -O1 -g -fsanitize=thread -fno-omit-frame-pointer)
target_link_options(omp_tsan PRIVATE -fsanitize=thread)
target_link_libraries(omp_tsan PRIVATE Eigen3::Eigen yaml-cpp GTest::gtest_main OpenMP::OpenMP_CXX ZLIB::ZLIB)

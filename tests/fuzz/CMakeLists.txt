# libFuzzer targets for the harness's parsers (docs/reliability.md). A project of its
# own, built with clang by scripts/fuzz.sh: each target compiles only its parser's sources, with
# AddressSanitizer and UndefinedBehaviorSanitizer, so the fuzz build stays small.
cmake_minimum_required(VERSION 3.18)
project(restock_fuzz C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
get_filename_component(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian builds PCL against VTK, whose exported targets need MPI::MPI_C to exist.
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
find_package(yaml-cpp REQUIRED)
find_package(mujoco 2.2.2 REQUIRED)
set(SANITIZE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# One target per parser: name, then its sources under the repository root.
function(restock_fuzz_target name)
  list(TRANSFORM ARGN PREPEND "${ROOT}/")
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${ROOT})
  target_include_directories(${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_options(${name} PRIVATE -O1 -g ${SANITIZE})
  target_link_options(${name} PRIVATE ${SANITIZE})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen ${PCL_LIBRARIES} yaml-cpp mujoco::mujoco)
endfunction()

restock_fuzz_target(pcd_fuzz core/io/pcd_format.cpp core/common/expected.cpp core/common/printable.cpp)
restock_fuzz_target(stl_fuzz core/geometry/mesh.cpp core/common/file_bytes.cpp core/common/expected.cpp)
restock_fuzz_target(yaml_fuzz core/common/yaml_fields.cpp core/common/file_bytes.cpp core/common/printable.cpp core/common/expected.cpp)
restock_fuzz_target(obj_fuzz core/io/mesh_formats.cpp core/geometry/mesh.cpp core/common/file_bytes.cpp core/common/expected.cpp)
restock_fuzz_target(ply_fuzz core/io/mesh_formats.cpp core/geometry/mesh.cpp core/common/file_bytes.cpp core/common/expected.cpp)
# MuJoCo (Debian's uninstrumented build) compiles the MJCF; our checks and readers of the model are fuzzed.
restock_fuzz_target(mjcf_fuzz sim/world/chain_from_mjcf.cpp sim/world/model_checks.cpp core/kinematics/serial_chain.cpp
                    core/geometry/pose.cpp core/common/expected.cpp)

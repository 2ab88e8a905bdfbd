cmake_minimum_required(VERSION 3.22)
project(superdem VERSION 0.1.0 LANGUAGES C CXX)

# Dependencies come from Debian 12's archive (cmake/bootstrap.sh installs them).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# -march=native: the force kernel is throughput-bound; results stay bit-reproducible for one
# binary on one machine (no -ffast-math: restarts must continue bit for bit and NaN guards work).
option(SUPERDEM_NATIVE "Tune for the build machine's CPU" ON)
set(SUPERDEM_OPT_FLAGS -O3 -fno-math-errno)
if(SUPERDEM_NATIVE)
  list(APPEND SUPERDEM_OPT_FLAGS -march=native)
endif()
# The force pass moves its lanes as whole rows where the CPU has AVX-512VL; this keeps the
# scalar moves instead, to check that both give the same bits (README, "Benchmarks").
option(SUPERDEM_SCALAR_GATHER "Force pass: scalar gather and scatter even with AVX-512" OFF)
if(SUPERDEM_SCALAR_GATHER)
  list(APPEND SUPERDEM_OPT_FLAGS -DSUPERDEM_SCALAR_GATHER)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
# Debian's parallel HDF5 (the Open MPI build): checkpoints are written with its C API.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C)

# The code version is written at every build (not at configure time, which left results
# naming an old commit): cmake/version.cmake rewrites generated/version.cpp only when
# `git describe` changes.
set(SUPERDEM_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(superdem_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${SUPERDEM_VERSION_CPP}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${SUPERDEM_VERSION_CPP}
  COMMENT "code version from git describe")

# The library: everything under src/ but the command's main().
file(GLOB_RECURSE SUPERDEM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER SUPERDEM_LIB_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cpp$")
add_library(superdem_lib STATIC ${SUPERDEM_LIB_SOURCES} ${SUPERDEM_VERSION_CPP})
add_dependencies(superdem_lib superdem_version)
target_include_directories(superdem_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_options(superdem_lib PUBLIC -Wall -Wextra ${SUPERDEM_OPT_FLAGS})
target_compile_definitions(superdem_lib PUBLIC
  SUPERDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The force pass rounds as written: no multiply and add fused by the compiler (its fused
# multiply-adds are the ones written as such), so that every path and lane position gives a
# contact the same bits, whatever the compiler's choice of which product to fuse
# (dynamics/force_pass.cpp, with the law of dynamics/law_blocks.hpp, which only it includes).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/dynamics/force_pass.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(superdem_lib SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(superdem_lib PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      CLI11::CLI11 fmt::fmt Threads::Threads ${HDF5_C_LIBRARIES} MPI::MPI_C)

add_executable(superdem src/cli/main.cpp)
target_link_libraries(superdem PRIVATE superdem_lib)

# Tests: one GoogleTest binary per ctest label; files mirror src/.
enable_testing()
include(GoogleTest)
function(superdem_test_binary name label)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${ARGN})
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE superdem_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SUPERDEM_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    SUPERDEM_BINARY="$<TARGET_FILE:superdem>"
    SUPERDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(${name} superdem)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()
superdem_test_binary(superdem_unit_tests unit ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
superdem_test_binary(superdem_validation_tests validation ${CMAKE_SOURCE_DIR}/tests/validation/*.cpp)
superdem_test_binary(superdem_restart_tests restart ${CMAKE_SOURCE_DIR}/tests/restart/*.cpp)
superdem_test_binary(superdem_slow_tests slow ${CMAKE_SOURCE_DIR}/tests/slow/*.cpp)

# The headless renderer (OSMesa + libpng), its own library, command and tests.
if(EXISTS ${CMAKE_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(analysis)  # the figures' analysis binaries (analysis/CMakeLists.txt)

# Benchmarks (never timed tests).
file(GLOB SUPERDEM_PERF_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/perf/*.cpp)
foreach(src ${SUPERDEM_PERF_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE superdem_lib)
endforeach()

# MPI tests (label mpi): one GoogleTest binary with its own main (MPI around the tests), run by
# mpirun on 1, 2, 3 and 4 ranks, oversubscribed (CI machines have 2 cores). Three ranks make a
# walled chain whose middle rank neighbours both others and whose ends do not.
file(GLOB SUPERDEM_MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/mpi/*.cpp)
if(SUPERDEM_MPI_TEST_SOURCES)
  add_executable(superdem_mpi_tests ${SUPERDEM_MPI_TEST_SOURCES})
  target_link_libraries(superdem_mpi_tests PRIVATE superdem_lib GTest::gtest)
  foreach(ranks 1 2 3 4)
    add_test(NAME mpi_${ranks}_ranks
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
                     $<TARGET_FILE:superdem_mpi_tests>)
    set_tests_properties(mpi_${ranks}_ranks PROPERTIES LABELS mpi TIMEOUT 120
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()

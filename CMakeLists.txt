cmake_minimum_required(VERSION 3.22)
# C as well as C++: the DDS issue's idlc_generate emits C.
project(tdswitch VERSION 0.1.0 LANGUAGES C CXX)

option(TDSWITCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TDSWITCH_BUILD_BENCH "Build the benchmarks" ON)
option(TDSWITCH_WITH_DDS "Build the DDS runtime (Cyclone DDS C API) and the topic types" ON)
option(TDSWITCH_WITH_FUZZYLITE "Check `tdswitch export --fll` against fuzzylite (libfuzzylite-dev) in tests and bench" ON)
option(TDSWITCH_WITH_PYTHON "Build the Python package tdswitch (pybind11, numpy; docs/python.md; the interpreter: TDSWITCH_PYTHON)" ON)
option(TDSWITCH_FUZZ "Build the libFuzzer targets, everything with ASan and UBSan (clang: CC=clang CXX=clang++; bench/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)
if(TDSWITCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TDSWITCH_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ... -DTDSWITCH_FUZZ=ON")
  endif()
  # Every library the targets link is instrumented for coverage and checked; the fuzz targets
  # themselves add -fsanitize=fuzzer (libFuzzer's main), tests/fuzz/CMakeLists.txt.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

# Each folder's target exports an include directory that holds only that folder (a link to it,
# under build/include/<folder>/), never the source root: `#include "plant/game.hpp"` compiles only
# in a target that links tdswitch_plant, so a dependency DESIGN's floors forbid fails to build.
function(tdswitch_folder_includes target folder scope)
  set(root ${CMAKE_BINARY_DIR}/include/${folder})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  target_include_directories(${target} ${scope} ${root})
endfunction()

# Floors, bottom up (docs/architecture.md, The floors): facl and runtime; the domain
# (messages, plant, controllers, switch); deploy and monitor; assembly; experiments; studies and
# launch; the executables in bin/.
add_subdirectory(facl)
if(TDSWITCH_WITH_DDS)
  find_package(CycloneDDS REQUIRED)
  find_package(Boost 1.74 REQUIRED COMPONENTS context)  # deploy/driver_fiber: the plant's steps on the receive thread
  add_subdirectory(idl)
endif()
add_subdirectory(runtime)  # without DDS: CPU pinning and the stop signal only
add_subdirectory(messages)
add_subdirectory(plant)
add_subdirectory(controllers)
add_subdirectory(switch)
if(TARGET tdswitch_runtime)
  add_subdirectory(deploy)
  add_subdirectory(monitor)
endif()
add_subdirectory(assembly)
add_subdirectory(experiments)
add_subdirectory(studies)
add_subdirectory(launch)
add_subdirectory(bin)
add_subdirectory(tools)
if(TDSWITCH_WITH_PYTHON)
  add_subdirectory(python)  # above the floors it binds, linking no DDS
endif()

# `cmake --install build --prefix P`: the executables, scripts and Python tools into P/bin (they find
# each other beside themselves, as in build/bin), the configurations into P/share/tdswitch/configs
# (the executables embed them; these are for reading and copying). tests/cli/install_test.sh runs them.
include(GNUInstallDirs)
foreach(exe tdswitch tdswitch-launch tdswitch-plant tdswitch-controller tdswitch-switch tdswitch-monitor
            tdswitch-controller-fastdds)
  if(TARGET ${exe})
    install(TARGETS ${exe} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
# The plot and bootstrap launchers install from tools/CMakeLists.txt, the package from python/.
install(PROGRAMS ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-certs DESTINATION ${CMAKE_INSTALL_BINDIR})
# What --version prints for the launchers and tdswitch-certs, imported from their own folder.
install(FILES ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch_version.py DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tdswitch/configs FILES_MATCHING PATTERN "*.yaml")

# fuzzylite is the reference for the FLL export in tests and bench only; tdswitch never links it.
if(TDSWITCH_WITH_FUZZYLITE AND (TDSWITCH_BUILD_TESTS OR TDSWITCH_BUILD_BENCH))
  list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
  find_package(fuzzylite REQUIRED)
endif()
if(TDSWITCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz targets: libFuzzer executables with TDSWITCH_FUZZ, else their corpus replays as tests.
if(TDSWITCH_FUZZ OR TDSWITCH_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(TDSWITCH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

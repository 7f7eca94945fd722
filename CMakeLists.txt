cmake_minimum_required(VERSION 3.25)
project(datri VERSION 0.1.0 LANGUAGES CXX)

# Middleware and learning back-ends; each later module checks these before building its parts.
option(DATRI_WITH_FASTDDS "Build the Fast DDS bus backend and DDS nodes" ON)
option(DATRI_WITH_CYCLONEDDS "Build the Cyclone DDS bus backend" ON)
option(DATRI_WITH_TORCH "Build the libtorch MAPPO trainer" ON)
option(DATRI_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DATRI_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(DATRI_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
# OpenCV is only the reference that tests and benchmarks compare against; the binaries never
# load it.
if(DATRI_BUILD_TESTS OR DATRI_BUILD_BENCHMARKS)
  list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
  find_package(OpenCVCalib3d 4 REQUIRED)
endif()
if(DATRI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(DATRI_WITH_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
endif()
if(DATRI_WITH_CYCLONEDDS)
  find_package(CycloneDDS REQUIRED)
endif()
if(DATRI_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

# Our own targets call datri_target_defaults(); third-party headers stay out of -Werror.
function(datri_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
endfunction()

if(DATRI_BUILD_TESTS)
  enable_testing()
endif()

# The version and commit every binary's --version prints and every report records
# (agents/core/base/build_info.h), fixed when CMake configures; "-dirty" marks uncommitted changes.
execute_process(COMMAND git describe --always --dirty --abbrev=12 --exclude=*
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE DATRI_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DATRI_COMMIT)
  set(DATRI_COMMIT "unknown")
endif()
file(WRITE ${PROJECT_BINARY_DIR}/generated/datri_version.h.tmp
     "#pragma once\n#define DATRI_VERSION \"${PROJECT_VERSION}\"\n#define DATRI_COMMIT \"${DATRI_COMMIT}\"\n")
configure_file(${PROJECT_BINARY_DIR}/generated/datri_version.h.tmp
               ${PROJECT_BINARY_DIR}/generated/datri_version.h COPYONLY)
include_directories(${PROJECT_BINARY_DIR}/generated)

add_subdirectory(agents)
add_subdirectory(target)
add_subdirectory(channel)
add_subdirectory(estimator)
add_subdirectory(idl)
add_subdirectory(trainer)
add_subdirectory(deploy)
if(DATRI_BUILD_TESTS)
  add_subdirectory(tests)
endif()

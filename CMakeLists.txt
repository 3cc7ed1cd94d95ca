cmake_minimum_required(VERSION 3.25)
project(touchtrack VERSION 0.1.0 LANGUAGES CXX)

# Tests and benchmarks build only when touchtrack is the top-level project (fmt's FMT_MASTER_PROJECT).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(TOUCHTRACK_TOP_LEVEL ON)
else()
  set(TOUCHTRACK_TOP_LEVEL OFF)
endif()
option(TOUCHTRACK_BUILD_TESTS "Build the GoogleTest suite" ${TOUCHTRACK_TOP_LEVEL})
option(TOUCHTRACK_BUILD_BENCH "Build the Google Benchmark programs" ${TOUCHTRACK_TOP_LEVEL})
option(TOUCHTRACK_WERROR "Treat warnings in our own code as errors" ON)
option(TOUCHTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TOUCHTRACK_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang, with TOUCHTRACK_SANITIZE)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TouchtrackTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# Data shipped in the repository, and the shared real data beside it (tests skip where absent).
set(TOUCHTRACK_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
set(TOUCHTRACK_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data CACHE PATH
    "Folder of real test data (models/, real/); tests that need it skip where absent")

add_subdirectory(src)
add_subdirectory(apps)

if(TOUCHTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TOUCHTRACK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TOUCHTRACK_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

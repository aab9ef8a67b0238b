# Poise: a centre-of-mass path in, full-body character animation out.
#
#   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2
#
# Everything comes from Debian packages (see README.md); nothing is downloaded.
cmake_minimum_required(VERSION 3.18)
project(Poise VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # static libs end up in _poise.so
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(POISE_WITH_TORCH "Build the learning library (needs libtorch-dev)" ON)
option(POISE_WITH_PYTHON "Build the _poise module for Blender" ON)
option(POISE_WITH_TESTS "Build the GoogleTest suites" ON)
option(POISE_WITH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# Blender on Debian runs the system Python; build the module for that one,
# never for a pyenv or virtualenv Python that happens to be first on PATH.
set(POISE_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python the _poise module is built for (Blender's)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

if(POISE_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

if(POISE_WITH_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(native)
if(POISE_WITH_PYTHON AND POISE_WITH_TORCH)
  add_subdirectory(addon)
endif()
if(POISE_WITH_TESTS)
  add_subdirectory(blend_tests)
endif()

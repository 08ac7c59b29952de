cmake_minimum_required(VERSION 3.25)
project(aerosens VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Release is -O2 (CMake's default -O3 is replaced) so that figures match the documented build.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(AEROSENS_WERROR "Treat warnings as errors (on in CI)" OFF)
option(AEROSENS_NATIVE "Compile with -march=native" OFF)
option(AEROSENS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AEROSENS_BUILD_TESTS "Build the tests" ON)
option(AEROSENS_BUILD_BENCH "Build the benchmarks" ON)

# Install layout (docs/library.md): libraries in lib/, headers under include/aerosens/ with the
# project's own include paths ("core/estimation/ekf.h"), the CMake package in lib/cmake/aerosens/.
include(GNUInstallDirs)
set(AEROSENS_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/aerosens)
set(AEROSENS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/aerosens)
# Generated public headers (core/common/version_number.h) are written here, mirroring the sources.
set(AEROSENS_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)

add_library(aerosens_warnings INTERFACE)
target_compile_options(aerosens_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(AEROSENS_WERROR)
  target_compile_options(aerosens_warnings INTERFACE -Werror)
endif()
if(AEROSENS_NATIVE)
  add_compile_options(-march=native)
endif()
if(AEROSENS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
# Optional MPI sweep backend (docs/cluster.md): ON when an MPI C++ library is found.
find_package(MPI COMPONENTS CXX QUIET)
option(AEROSENS_MPI "Build the MPI sweep backend (mpirun -n N aerosens sweep ...)" ${MPI_CXX_FOUND})
if(AEROSENS_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "AEROSENS_MPI=ON but no MPI C++ library was found (apt-get install libopenmpi-dev openmpi-bin)")
endif()

# Optional Python module (docs/python.md): ON when pybind11 and a Python 3 with its headers are
# found. Debian's pybind11 and numpy belong to the Python of the same prefix (/usr/bin/python3), so
# that one is preferred over a python3 earlier on PATH (pyenv); -DPython3_EXECUTABLE=... overrides.
find_path(AEROSENS_PYBIND11_INCLUDE_DIR pybind11/pybind11.h)
if(AEROSENS_PYBIND11_INCLUDE_DIR AND NOT DEFINED Python3_EXECUTABLE
   AND NOT DEFINED Python3_ROOT_DIR)
  cmake_path(GET AEROSENS_PYBIND11_INCLUDE_DIR PARENT_PATH Python3_ROOT_DIR)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(_aerosens_python_default ON)
else()
  set(_aerosens_python_default OFF)
endif()
option(AEROSENS_PYTHON "Build the Python module (pybind11)" ${_aerosens_python_default})
if(AEROSENS_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "AEROSENS_PYTHON=ON but pybind11 or the Python 3 headers were not found "
                      "(apt-get install pybind11-dev python3-dev)")
endif()

# Git revision, recorded in study.json and logs for provenance.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE AEROSENS_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT AEROSENS_GIT_REVISION)
  set(AEROSENS_GIT_REVISION "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE _aerosens_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_aerosens_dirty)
    string(APPEND AEROSENS_GIT_REVISION "+dirty")
  endif()
endif()

add_subdirectory(core)
add_subdirectory(sweeps)
add_subdirectory(identification)
add_subdirectory(reports)
add_subdirectory(apps)
if(AEROSENS_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)
if(AEROSENS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(AEROSENS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

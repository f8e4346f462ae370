cmake_minimum_required(VERSION 3.22)
project(mfstudy VERSION 0.1.0 LANGUAGES CXX)
# The static libraries are linked into the Python module (python/) as well as
# the program: position independent code.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Simbody 3.7's headers do not compile as C++20 with g++ 12.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# gold links the test executables about three times faster than ld.bfd.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=gold MFSTUDY_HAS_GOLD)
if(MFSTUDY_HAS_GOLD)
  add_link_options(-fuse-ld=gold)
endif()
add_compile_options(-Wall -Wextra -Wshadow)
# CI builds with -Werror (scripts/test.sh): a new warning fails the build there.
option(MFSTUDY_WERROR "Treat compiler warnings as errors" OFF)
if(MFSTUDY_WERROR)
  add_compile_options(-Werror)
endif()

# The study's rooms and the test suites compile as unity builds (batches of
# 4 units share their headers' parse: docs/benchmarks.md, "The build"). Off,
# each file compiles alone, so a file that lacks an include it needs fails to
# build: scripts/sanitize.sh builds so.
option(MFSTUDY_UNITY_BUILD "Compile the study's rooms and the tests as unity builds" ON)

# Eigen before CGAL: CGALConfig prepends its own Find modules.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(GIF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLU REQUIRED IMPORTED_TARGET glu)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)

# Debian's Simbody is built without NDEBUG and StateImpl.h changes layout under
# it: every source file that includes Simbody headers must undefine it, and only
# those (elsewhere Eigen's assertions stay off, as in every other target).
function(mfstudy_uses_simbody)
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -UNDEBUG)
endfunction()

# MuJoCo, the second engine (plant.engine "mujoco"), is optional: without it
# a study that asks for it is refused and its tests skip with the reason.
option(MFSTUDY_MUJOCO "Build the MuJoCo engine where libmujoco-dev is found" ON)
set(MFSTUDY_HAVE_MUJOCO OFF)
if(MFSTUDY_MUJOCO)
  find_package(mujoco 2.2 CONFIG QUIET)
  if(mujoco_FOUND)
    set(MFSTUDY_HAVE_MUJOCO ON)
  else()
    message(STATUS "MuJoCo not found (Debian: libmujoco-dev): the mujoco "
                   "engine is left out and its tests skip")
  endif()
endif()

add_subdirectory(control)
add_subdirectory(surfaces)
add_subdirectory(model)
add_subdirectory(report)
add_subdirectory(study)

option(MFSTUDY_PYTHON "Build the Python module where pybind11 is found" ON)
if(MFSTUDY_PYTHON)
  add_subdirectory(python)
endif()

# libFuzzer targets: a clang build with -fsanitize=fuzzer-no-link (scripts/fuzz.sh).
option(MFSTUDY_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(MFSTUDY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Our own switch: a dependency's CMake config sets BUILD_TESTING=OFF in the cache.
option(MFSTUDY_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ON)
if(MFSTUDY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

cmake_minimum_required(VERSION 3.25)
project(visforce VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Used through add_subdirectory or FetchContent, visforce builds its libraries and the CLI only.
option(VISFORCE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(VISFORCE_BUILD_BENCH "Build the benchmarks" OFF)
option(VISFORCE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VISFORCE_TSAN "Build with ThreadSanitizer; the tests are those of the parallel parts only" OFF)
option(VISFORCE_INSTALL "Install the libraries, headers, CLI, CMake package and visforce.pc" ${PROJECT_IS_TOP_LEVEL})
option(VISFORCE_FUZZ "Build the fuzz targets of fuzz/ (libFuzzer; needs clang)" OFF)
# The optional layers and the Python package (docs/building.md). An OFF one is not built, its
# dependencies are not looked for, and visforce/config.hpp says so to the code that would use it.
# The smallest build, all four OFF, is core, sim, analysis, io, run, sweep, report and the CLI.
option(VISFORCE_WITH_URDF
  "Build the robot layer: serial arms from URDF on KDL (needs liborocos-kdl-dev, liburdfdom-dev)" ON)
option(VISFORCE_WITH_MUJOCO "Build the mujoco layer: the MuJoCo plant and MJCF export (needs libmujoco-dev)" ON)
# The rendered camera renders with MuJoCo, so its default follows VISFORCE_WITH_MUJOCO.
option(VISFORCE_WITH_VISION
  "Build the vision layer: the rendered camera (needs VISFORCE_WITH_MUJOCO, OpenCV, EGL and OSMesa)" ${VISFORCE_WITH_MUJOCO})
# VISFORCE_PYTHON, the old name, is read once into VISFORCE_WITH_PYTHON and dropped from the cache,
# so that a later -DVISFORCE_WITH_PYTHON is not overridden by a stale old one.
if(DEFINED VISFORCE_PYTHON)
  message(DEPRECATION "visforce: VISFORCE_PYTHON is deprecated, use VISFORCE_WITH_PYTHON "
                      "(VISFORCE_WITH_PYTHON=${VISFORCE_PYTHON} taken from it)")
  set(VISFORCE_WITH_PYTHON ${VISFORCE_PYTHON} CACHE BOOL
      "Build the Python package visforce when pybind11, Python 3's headers and numpy are found" FORCE)
  unset(VISFORCE_PYTHON CACHE)
  unset(VISFORCE_PYTHON)
endif()
option(VISFORCE_WITH_PYTHON "Build the Python package visforce when pybind11, Python 3's headers and numpy are found" ON)
option(VISFORCE_WITH_VIEW
  "Build visforce view, the local web viewer (needs libcpp-httplib-dev, libjs-three, libjs-dygraphs)" ON)
if(VISFORCE_WITH_VISION AND NOT VISFORCE_WITH_MUJOCO)
  message(FATAL_ERROR "visforce: VISFORCE_WITH_VISION=ON needs VISFORCE_WITH_MUJOCO=ON (the rendered camera renders "
                      "with MuJoCo's offscreen renderer); configure with -DVISFORCE_WITH_VISION=OFF too, or with MuJoCo")
endif()
# Unity builds (docs/ci.md): each layer's, the CLI's, the Python module's and each test executable's
# sources compiled a batch at a time, so that the heavy headers (Eigen, nlohmann-json, GoogleTest,
# pybind11) are parsed and their templates compiled once per batch instead of once per file. OFF
# recompiles only the file that changed, for a developer's edit-compile loop.
option(VISFORCE_UNITY_BUILD "Compile visforce's own targets as unity builds" ${PROJECT_IS_TOP_LEVEL})
set(VISFORCE_UNITY_BATCH_SIZE 16 CACHE STRING "Source files per unity batch")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
# Debian ships NLopt's C and C++ configurations side by side; take the C++ one.
find_package(NLopt REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
# KDL and urdfdom for the robot layer (cmake/visforce_robot_deps.cmake).
if(VISFORCE_WITH_URDF)
  include(cmake/visforce_robot_deps.cmake)
endif()
# MuJoCo 2.2.2 (libmujoco-dev); its CMake config needs libqhull-dev to be installed.
if(VISFORCE_WITH_MUJOCO)
  find_package(mujoco REQUIRED CONFIG)
endif()
# OpenCV (core, imgproc, calib3d), EGL and OSMesa for the rendered camera (the vision layer).
if(VISFORCE_WITH_VISION)
  include(cmake/visforce_vision_deps.cmake)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(VISFORCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VISFORCE_TSAN)
  if(VISFORCE_SANITIZE)
    message(FATAL_ERROR "VISFORCE_TSAN and VISFORCE_SANITIZE cannot be combined: ThreadSanitizer and AddressSanitizer "
                        "each need the whole address space layout; build them in separate folders")
  endif()
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()

# libFuzzer: the library instrumented for coverage (fuzzer-no-link) and checked by ASan and UBSan;
# the fuzz targets alone link libFuzzer's main (fuzz/CMakeLists.txt).
if(VISFORCE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VISFORCE_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/visforce_layer.cmake)
include(cmake/visforce_package.cmake)

configure_file(include/visforce/version.hpp.in ${PROJECT_BINARY_DIR}/generated/visforce/version.hpp @ONLY)
# 1 or 0 for each optional layer: VISFORCE_HAS_URDF, VISFORCE_HAS_MUJOCO, VISFORCE_HAS_VISION,
# VISFORCE_HAS_VIEW.
foreach(layer IN ITEMS URDF MUJOCO VISION VIEW)
  if(VISFORCE_WITH_${layer})
    set(VISFORCE_HAS_${layer} 1)
  else()
    set(VISFORCE_HAS_${layer} 0)
  endif()
endforeach()
configure_file(include/visforce/config.hpp.in ${PROJECT_BINARY_DIR}/generated/visforce/config.hpp @ONLY)
message(STATUS "visforce: VISFORCE_WITH_URDF=${VISFORCE_WITH_URDF} VISFORCE_WITH_MUJOCO=${VISFORCE_WITH_MUJOCO} VISFORCE_WITH_VISION=${VISFORCE_WITH_VISION} "
               "VISFORCE_WITH_PYTHON=${VISFORCE_WITH_PYTHON} VISFORCE_WITH_VIEW=${VISFORCE_WITH_VIEW}")

add_subdirectory(src)

# The umbrella target: every layer.
add_library(visforce INTERFACE)
add_library(visforce::visforce ALIAS visforce)
get_property(visforce_layers GLOBAL PROPERTY VISFORCE_LAYERS)
target_link_libraries(visforce INTERFACE ${visforce_layers})

add_executable(visforce_cli
  app/main.cpp app/cmd_run.cpp app/cmd_certify.cpp app/cmd_margins.cpp app/cmd_tune.cpp app/cmd_export_mjcf.cpp app/cmd_sweep.cpp app/cmd_plot.cpp app/cmd_report.cpp app/cmd_schema.cpp app/cmd_view.cpp)
set_target_properties(visforce_cli PROPERTIES OUTPUT_NAME visforce)
visforce_unity(visforce_cli)
target_link_libraries(visforce_cli PRIVATE visforce CLI11::CLI11 nlohmann_json::nlohmann_json)
if(VISFORCE_WITH_VIEW)
  target_link_libraries(visforce_cli PRIVATE visforce_view)
endif()

# The Python package (python/), its own layer on the public API of all the others.
if(VISFORCE_WITH_PYTHON)
  include(cmake/visforce_python.cmake)
  if(VISFORCE_PYTHON_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "visforce: the Python package is not built (needs pybind11-dev, python3-dev, python3-numpy)")
  endif()
endif()

if(VISFORCE_INSTALL)
  visforce_install()
endif()

if(VISFORCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Not with VISFORCE_TSAN, whose build is the parallel parts' tests alone (tests/CMakeLists.txt), nor
# with VISFORCE_SANITIZE: the replays' inputs run under ASan and UBSan in make fuzz-smoke, whose
# every target first runs its whole corpus and regression inputs (docs/ci.md). Nor with a selection
# of the tests (VISFORCE_TEST_LAYERS, tests/CMakeLists.txt), which leaves them to the whole suite.
if(VISFORCE_FUZZ OR (VISFORCE_BUILD_TESTS AND NOT VISFORCE_TSAN AND NOT VISFORCE_SANITIZE AND NOT VISFORCE_TEST_LAYERS))
  add_subdirectory(fuzz)
endif()
if(VISFORCE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

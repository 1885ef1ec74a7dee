find_package(GTest REQUIRED)
include(GoogleTest)

# One test source per source file it mirrors, in tests/<layer>/ as the sources are in src/<layer>/;
# the paper's identities in paper/, the command line in cli/.
set(VISFORCE_TESTS
  core/test_arm
  core/test_camera
  core/test_controller
  core/test_format
  core/test_storage
  core/test_target
  core/test_target_observer
  core/test_visual_force_error
  core/test_wall
  robot/test_robot_model
  robot/test_urdf_chain
  chain/test_planar_chain
  chain/test_chain_loop
  chain/test_chain_certificate
  chain/test_chain_two_channel
  chain/test_chain_sampled_controller
  chain/test_chain_sampled_simulation
  spatial/test_wall_task
  spatial/test_spatial_loop
  spatial/test_spatial_sampled
  spatial/test_spatial_observer
  spatial/test_spatial_dissipation
  paper/test_lemma1
  paper/test_theorem1
  sim/test_allocation
  sim/test_observed_simulation
  sim/test_sampled_controller
  sim/test_sampled_simulation
  sim/test_simulation
  sim/test_simulation_options
  sim/test_sensing
  analysis/test_certificate
  analysis/test_certify
  analysis/test_dissipation
  analysis/test_two_channel
  analysis/test_margins
  analysis/test_worst_case
  analysis/test_margins_estimated
  analysis/test_chain_margins
  analysis/test_observer_steady_state
  analysis/test_tune
  analysis/test_tune_chain
  analysis/test_spatial_region_search
  analysis/test_spatial_certify
  analysis/test_spatial_margins
  io/test_output
  io/test_overrides
  io/test_run_data
  io/test_scenario
  io/test_scenario_base
  io/test_scenario_dump
  io/test_scenario_schema
  io/test_scenario_urdf_arm
  io/test_scenario_spatial
  io/test_spatial_output
  io/test_scenario_margins
  io/test_scenario_observer
  io/test_scenario_sensing
  io/test_scenario_vision
  io/test_camera_output
  mujoco/test_mujoco_model
  mujoco/test_mujoco_plant
  mujoco/test_mujoco_sampled
  mujoco/test_panda_model
  mujoco/test_robot_against_mujoco
  mujoco/test_urdf_plant
  mujoco/test_spatial_plant
  vision/test_camera_video
  vision/test_lens
  vision/test_scene_renderer
  vision/test_spatial_scene_renderer
  vision/test_rendered_camera
  vision/test_target_detector
  vision/test_vision_allocation
  run/test_run_scenario
  run/test_availability
  sweep/test_sweep_spec
  sweep/test_sweep
  sweep/test_sweep_journal
  sweep/test_sweep_stress
  report/test_plot
  report/test_plot_sampling_map
  report/test_plot_stability_map
  report/test_plot_tradeoff
  report/test_plot_observer
  report/test_plot_camera
  report/test_plot_spatial
  report/test_report
  report/test_report_verdicts
  report/test_report_spatial
  cli/test_cli
  cli/test_cli_bad_input
  cli/test_cli_margins
  cli/test_cli_vision
  cli/test_cli_full_disk
  cli/test_cli_signals
  cli/test_cli_paths
  cli/test_cli_exit_status
  cli/test_cli_options
  cli/test_cli_progress
  cli/test_cli_schema
  cli/test_cli_urdf_arm
  cli/test_cli_spatial
  view/test_view_api
  view/test_view_server
)

# These share one costly result between their tests (the paper scenarios' certificates, with
# the full worst-case search) and so are executables of their own, each run as one process.
set(VISFORCE_WHOLE_EXECUTABLE_TESTS analysis/test_certify analysis/test_tune)
# They are the paper-scale reproductions (every paper scenario's certificate with the default
# worst-case family of 120 probes, tune at its default budget): under ASan and UBSan they took 400 s
# and 190 s of CPU, 70 % of that suite's (docs/ci.md). make test-sanitize leaves them out: the
# same code runs there at a smaller size through the command's tests (certify's worst-case search in
# cli/test_cli_progress, tune in cli/test_cli_progress and cli/test_cli_options), and at full size
# in make test's build.
option(VISFORCE_TEST_REPRODUCTIONS "Build and run the paper-scale reproductions (test_certify, test_tune)" ON)
if(NOT VISFORCE_TEST_REPRODUCTIONS)
  list(REMOVE_ITEM VISFORCE_TESTS ${VISFORCE_WHOLE_EXECUTABLE_TESTS})
endif()
# The vision layer's tests keep an executable per file (test_vision_allocation also interposes
# malloc for its whole process): in one executable of all of them, LeakSanitizer's tracer crashed at
# the exit of RenderedCamera.AKnownLensIsUndoneAndAnUnknownOneShowsAsPredicted, every time under
# ctest, on a garbage dynamic-TLS entry left after Mesa's drivers (docs/ci.md); in its own it never did.
set(VISFORCE_PER_FILE_LAYERS vision)

# The tests of the parallel parts (oneTBB's parallel_for in the sweep, the worst-case search and the
# margins map), labelled tsan: the files that hold them and, per layer, the gtest filter that picks
# them out of that layer's executable. With VISFORCE_TSAN (make test-tsan) these files are all that
# is built: ThreadSanitizer slows a run 5-15 times, and the sequential rest has nothing for it to
# find. Python's run_many is not among them: its extension cannot be loaded into an uninstrumented
# interpreter.
set(VISFORCE_TSAN_TESTS analysis/test_margins analysis/test_worst_case sweep/test_sweep sweep/test_sweep_stress)
set(VISFORCE_TSAN_FILTER_analysis "Margins.DeterministicWhateverTheThreadCount:*/WorstCaseThreads.*")
set(VISFORCE_TSAN_FILTER_sweep "SweepTest.*")
if(VISFORCE_TSAN)
  set(VISFORCE_TESTS ${VISFORCE_TSAN_TESTS})
endif()
# The optional layers' own tests only with the layers (docs/building.md); the tests of the other
# layers that run the MuJoCo plant or the rendered camera skip those runs by visforce/config.hpp.
if(NOT VISFORCE_WITH_URDF)
  list(FILTER VISFORCE_TESTS EXCLUDE REGEX "^robot/|^chain/|^spatial/|^mujoco/test_panda_model$|^mujoco/test_robot_against_mujoco$|^mujoco/test_urdf_plant$|^mujoco/test_spatial_plant$")
endif()
if(NOT VISFORCE_WITH_MUJOCO)
  list(FILTER VISFORCE_TESTS EXCLUDE REGEX "^mujoco/")
endif()
if(NOT VISFORCE_WITH_VISION)
  list(FILTER VISFORCE_TESTS EXCLUDE REGEX "^vision/|^cli/test_cli_vision$")
endif()
if(NOT VISFORCE_WITH_VIEW)
  list(FILTER VISFORCE_TESTS EXCLUDE REGEX "^view/")
endif()
# Only the test folders named (make test-minimal's: the tests whose code differs without the optional
# layers; docs/building.md). Empty: all of them.
set(VISFORCE_TEST_LAYERS "" CACHE STRING "The folders of tests/ to build, e.g. run,cli,sweep (empty: all)")
if(VISFORCE_TEST_LAYERS)
  string(REPLACE "," ";" test_layers "${VISFORCE_TEST_LAYERS}")
  set(selected "")
  foreach(path IN LISTS VISFORCE_TESTS)
    string(REGEX REPLACE "/.*" "" layer ${path})
    if(layer IN_LIST test_layers)
      list(APPEND selected ${path})
    endif()
  endforeach()
  set(VISFORCE_TESTS ${selected})
endif()

# One executable per layer, test_<layer>, of the files above (those with executables of their own
# apart, named as their file): each links the whole library and GoogleTest once, not once per file.
set(test_executables "")
foreach(path IN LISTS VISFORCE_TESTS)
  string(REGEX REPLACE "/.*" "" layer ${path})
  if(path IN_LIST VISFORCE_WHOLE_EXECUTABLE_TESTS OR layer IN_LIST VISFORCE_PER_FILE_LAYERS)
    get_filename_component(name ${path} NAME)
    if(path IN_LIST VISFORCE_WHOLE_EXECUTABLE_TESTS)
      set(whole_${name} TRUE)
    endif()
  else()
    set(name test_${layer})
  endif()
  if(NOT name IN_LIST test_executables)
    list(APPEND test_executables ${name})
    set(layer_of_${name} ${layer})
    set(sources_of_${name} "")
  endif()
  list(APPEND sources_of_${name} ${path}.cpp)
endforeach()

# Compile flags of the test executables alone, after the build's own (the libraries they test keep
# theirs): `make test` compiles the tests at -O1, their thin bodies calling into the -O3 libraries;
# `make test-sanitize` leaves UBSan's pointer checks out of them (the Makefile says why).
set(VISFORCE_TEST_CXX_FLAGS "" CACHE STRING "Compile flags added to the test executables' own")
separate_arguments(visforce_test_cxx_flags UNIX_COMMAND "${VISFORCE_TEST_CXX_FLAGS}")

foreach(name IN LISTS test_executables)
  set(layer ${layer_of_${name}})
  add_executable(${name} ${sources_of_${name}})
  visforce_unity(${name})
  target_compile_options(${name} PRIVATE ${visforce_test_cxx_flags})
  target_link_libraries(${name} PRIVATE visforce::visforce GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  # Tests that call MuJoCo directly link it themselves: the library keeps it private.
  if(layer STREQUAL "mujoco")
    target_link_libraries(${name} PRIVATE mujoco::mujoco)
  endif()
  # test_panda_model reads models/panda.urdf with urdfdom (the robot layer's, found with it) as well
  # as with MuJoCo.
  if(layer STREQUAL "mujoco" AND VISFORCE_WITH_URDF)
    target_link_libraries(${name} PRIVATE urdfdom::urdfdom_model)
  endif()
  # Tests that call OpenCV directly link it themselves: the vision layer keeps it private.
  if(layer STREQUAL "vision")
    target_link_libraries(${name} PRIVATE visforce_deps::opencv_core visforce_deps::opencv_imgproc
                                          visforce_deps::opencv_calib3d)
  endif()
  # The viewer's tests call its library and, for the server's, cpp-httplib's client.
  if(layer STREQUAL "view")
    target_link_libraries(${name} PRIVATE visforce_view PkgConfig::VISFORCE_HTTPLIB)
  endif()
  # The dump test reads its fixture's key paths with yaml-cpp, which io keeps private.
  if(layer STREQUAL "io")
    target_link_libraries(${name} PRIVATE yaml-cpp)
  endif()
  target_compile_definitions(${name} PRIVATE
    VISFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VISFORCE_CLI="$<TARGET_FILE:visforce_cli>")
  add_dependencies(${name} visforce_cli)
  set(tsan_filter "${VISFORCE_TSAN_FILTER_${layer}}")
  if(whole_${name})
    add_test(NAME ${name} COMMAND ${name})
    # COST: the longest tests, started first, so that no core waits for one at the end.
    set_tests_properties(${name} PROPERTIES TIMEOUT 1200 COST 1000)
  elseif(tsan_filter)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${tsan_filter}" PROPERTIES TIMEOUT 600 LABELS tsan)
    # The rest of the executable, unlabelled, in the ordinary build only.
    if(NOT VISFORCE_TSAN)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${tsan_filter}" PROPERTIES TIMEOUT 600)
    endif()
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

if(VISFORCE_TSAN)
  return()
endif()

# The installed package: examples/ built against `cmake --install` alone, and pkg-config.
if(VISFORCE_INSTALL)
  add_subdirectory(install)
endif()

# The layers' dependencies, from the #include lines of include/, src/ and app/; the self-test
# feeds the checker fake trees with one bad include each, so that it is known to fail.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.layers
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME architecture.self_test
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py --self-test)
set_tests_properties(architecture.layers architecture.self_test PROPERTIES LABELS architecture TIMEOUT 60)
# The code the README and the manual show is the files that are built and tested: examples/slurm/'s
# scripts (make test-slurm runs those on Slurm) and the README's C++ (the install test builds it).
add_test(NAME docs.code_blocks
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_code_blocks.py --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.code_blocks PROPERTIES LABELS docs TIMEOUT 60)
# scripts/install-deps.sh's groups: each package in exactly one, all their union (installs nothing).
add_test(NAME scripts.install_deps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_install_deps.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.install_deps PROPERTIES LABELS scripts TIMEOUT 60)

# The Python package's tests (pytest), when the package is built.
if(TARGET visforce_python)
  add_subdirectory(python)
endif()

# visforce view's page in headless Chromium and its server under load (tests/view/), with the
# system's interpreter, whose Debian packages hold selenium. Under the sanitizers the load test
# alone (its server is the sanitized command; the browser test's time is Chromium's), for 5 s.
if(TARGET visforce_view)
  set(view_tests load)
  if(NOT VISFORCE_SANITIZE)
    list(APPEND view_tests browser)
  endif()
  foreach(name IN LISTS view_tests)
    add_test(NAME view.${name}
      COMMAND /usr/bin/python3 -m pytest -q -s -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/view/test_view_${name}.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(view.${name} PROPERTIES LABELS view TIMEOUT 600
      ENVIRONMENT "VISFORCE_CLI=$<TARGET_FILE:visforce_cli>;VISFORCE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;VISFORCE_VIEW_LOAD_SECONDS=5")
  endforeach()
endif()

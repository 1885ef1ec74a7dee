find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per source file it mirrors.
set(VISFORCE_TESTS
  test_arm
  test_camera
  test_wall
  test_target
  test_visual_force_error
  test_controller
  test_storage
  test_lemma1
  test_theorem1
  test_simulation
  test_scenario
  test_cli
  test_dissipation
  test_certificate
  test_certify
  test_mujoco_model
  test_mujoco_plant
  test_allocation
  test_sweep
  test_output
  test_plot
  test_report
)

# These share one costly result between their tests (the paper scenarios' certificates, with
# the full worst-case search) and so run as one process each.
set(VISFORCE_WHOLE_EXECUTABLE_TESTS test_certify)

foreach(name IN LISTS VISFORCE_TESTS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE visforce::visforce GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    VISFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VISFORCE_CLI="$<TARGET_FILE:visforce_cli>")
  add_dependencies(${name} visforce_cli)
  if(name IN_LIST VISFORCE_WHOLE_EXECUTABLE_TESTS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 1200)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The fuzz targets (docs/fuzzing.md): one per input that comes from outside, each a
# LLVMFuzzerTestOneInput in fuzz_<name>.cpp.
#   VISFORCE_FUZZ (clang): each linked with libFuzzer, ASan and UBSan, as fuzz_<name>; the target
#     fuzz_targets builds them all. scripts/fuzz.sh runs them.
#   otherwise (the test suite): each linked with replay_main.cpp as fuzz_<name>_replay, and a test
#     fuzz.<name> replays its committed corpus and regression inputs, so that `make test` checks
#     every finding ever fixed without libFuzzer.
set(VISFORCE_FUZZ_TARGETS scenario override sensing observer sweep_file journal run_folder)
if(TARGET visforce_view_request)
  list(APPEND VISFORCE_FUZZ_TARGETS view_request)
endif()

if(VISFORCE_FUZZ)
  # The part of the sweep layer that reads sweep files and journals: the rest of the layer (the
  # runs, through run, mujoco, vision and analysis) is not needed, and not built with the fuzzer.
  add_library(visforce_fuzz_sweep STATIC
    ${PROJECT_SOURCE_DIR}/src/sweep/spec.cpp ${PROJECT_SOURCE_DIR}/src/sweep/draws.cpp
    ${PROJECT_SOURCE_DIR}/src/sweep/columns.cpp ${PROJECT_SOURCE_DIR}/src/sweep/journal.cpp
    ${PROJECT_SOURCE_DIR}/src/sweep/text.cpp)
  target_include_directories(visforce_fuzz_sweep PUBLIC ${PROJECT_SOURCE_DIR}/src)
  visforce_unity(visforce_fuzz_sweep)
  target_link_libraries(visforce_fuzz_sweep PUBLIC visforce::io PRIVATE yaml-cpp)
  set(fuzz_sweep visforce_fuzz_sweep)
  # The generated seeds (scripts/fuzz.sh seeds): short run folders and journals.
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_compile_definitions(fuzz_make_seeds PRIVATE VISFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_make_seeds PRIVATE visforce_fuzz_sweep visforce::io visforce::sim)
else()
  set(fuzz_sweep visforce::sweep)
endif()

add_custom_target(fuzz_targets)
foreach(name IN LISTS VISFORCE_FUZZ_TARGETS)
  if(VISFORCE_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets ${target})
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  visforce_unity(${target})
  target_compile_definitions(${target} PRIVATE VISFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE visforce::io)
  if(name MATCHES "^(sweep_file|journal)$")
    target_link_libraries(${target} PRIVATE ${fuzz_sweep} yaml-cpp)
  elseif(name STREQUAL "run_folder")
    target_link_libraries(${target} PRIVATE visforce::report)
  elseif(name STREQUAL "view_request")
    target_link_libraries(${target} PRIVATE visforce_view_request)
  endif()
  if(NOT VISFORCE_FUZZ)
    add_test(NAME fuzz.${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz.${name} PROPERTIES ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endforeach()

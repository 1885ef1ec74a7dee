find_package(benchmark REQUIRED)
add_executable(visforce_bench bench_closed_loop.cpp bench_mujoco.cpp bench_sampled.cpp bench_margins.cpp bench_observer.cpp
  bench_render.cpp bench_vision.cpp)
target_link_libraries(visforce_bench PRIVATE visforce::visforce benchmark::benchmark benchmark::benchmark_main mujoco::mujoco)
# The vision benchmarks draw their frames with the tests' synthetic targets (tests/vision/).
target_include_directories(visforce_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(visforce_bench PRIVATE VISFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

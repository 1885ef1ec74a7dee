find_package(benchmark REQUIRED)
add_executable(visforce_bench bench_closed_loop.cpp bench_mujoco.cpp)
target_link_libraries(visforce_bench PRIVATE visforce::visforce benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(visforce_bench PRIVATE VISFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

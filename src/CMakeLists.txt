# The library, one target per layer, in the order they depend on each other (docs/architecture.md).
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(mujoco)
add_subdirectory(run)
add_subdirectory(sweep)
add_subdirectory(report)

# run_scenario: the one entry that picks the plant and the integrator of a scenario; write_run: its files.
# It links the optional layers that are built; availability.cpp refuses a scenario that needs one that is not.
set(run_private visforce::io)
if(VISFORCE_WITH_URDF)
  list(APPEND run_private visforce::chain visforce::spatial)
endif()
if(VISFORCE_WITH_MUJOCO)
  list(APPEND run_private visforce::mujoco)
endif()
if(VISFORCE_WITH_VISION)
  list(APPEND run_private visforce::vision)
endif()
set(run_sources run_scenario.cpp write_run.cpp availability.cpp)
if(VISFORCE_WITH_URDF)
  list(APPEND run_sources run_spatial.cpp)
endif()
visforce_layer(run
  SOURCES ${run_sources}
  PUBLIC visforce::sim nlohmann_json::nlohmann_json
  PRIVATE ${run_private})

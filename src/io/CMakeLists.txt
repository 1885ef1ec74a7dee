# Files: scenario YAML, trajectory.csv, summary.json and run folders.
# A URDF arm (arm.urdf) is loaded and checked when the scenario is read, and its run written; so is
# a three-dimensional scenario's (task: {space: spatial}).
set(io_public visforce::core visforce::sim nlohmann_json::nlohmann_json)
set(io_urdf_sources "")
if(VISFORCE_WITH_URDF)
  list(APPEND io_public visforce::chain visforce::spatial)
  set(io_urdf_sources chain_output.cpp scenario_spatial.cpp spatial_output.cpp)
endif()
visforce_layer(io
  SOURCES scenario_yaml.cpp scenario_base.cpp section.cpp overrides.cpp scenario_plant.cpp scenario_simulation.cpp
          scenario_motion.cpp scenario_controller.cpp scenario_analysis.cpp scenario_json.cpp
          scenario_schema.cpp output.cpp run_data.cpp scenario_sensing.cpp file_error.cpp temp_files.cpp
          scenario_urdf_arm.cpp ${io_urdf_sources}
  PUBLIC ${io_public}
  PRIVATE yaml-cpp)

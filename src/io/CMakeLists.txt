# Files: scenario YAML, trajectory.csv, summary.json and run folders.
visforce_layer(io
  SOURCES scenario_yaml.cpp scenario_json.cpp output.cpp run_data.cpp
  PUBLIC visforce::core visforce::sim nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)

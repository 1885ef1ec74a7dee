# run_scenario: the one entry that picks the plant and the integrator of a scenario.
visforce_layer(run
  SOURCES run_scenario.cpp
  PUBLIC visforce::sim nlohmann_json::nlohmann_json
  PRIVATE visforce::io visforce::mujoco visforce::vision)

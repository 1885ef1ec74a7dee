# run_scenario: the one entry that picks the plant and the integrator of a scenario; write_run: its files.
visforce_layer(run
  SOURCES run_scenario.cpp write_run.cpp
  PUBLIC visforce::sim nlohmann_json::nlohmann_json
  PRIVATE visforce::io visforce::mujoco visforce::vision)

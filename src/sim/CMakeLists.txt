# The closed loop (21), its simulation, and the scenario as data.
visforce_layer(sim
  SOURCES closed_loop.cpp simulation.cpp simulation_options.cpp monitor.cpp scenario.cpp sensing.cpp
          sampled_sensors.cpp sampled_controller.cpp sampled_events.cpp sampled_simulation.cpp
  PUBLIC visforce::core
  PRIVATE Boost::boost)

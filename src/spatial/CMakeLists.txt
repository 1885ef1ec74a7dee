# The three-dimensional visual force task on a serial arm from URDF: the wall, the virtual image, the
# orientation error and the task Jacobian (docs/three-d.md).
visforce_layer(spatial
  SOURCES wall_task.cpp spatial_controller.cpp spatial_loop.cpp spatial_dissipation.cpp spatial_scenario.cpp
          spatial_sampled_controller.cpp spatial_sampled_simulation.cpp
  PUBLIC visforce::robot visforce::sim
  PRIVATE Boost::boost)

# The MuJoCo plant: MJCF export, the MuJoCo loop and its comparison with the analytic plant.
visforce_layer(mujoco
  SOURCES mjcf.cpp handlers.cpp model.cpp loop_parts.cpp loop.cpp sampled_loop.cpp comparison.cpp
  PUBLIC visforce::core visforce::sim visforce::io
  PRIVATE mujoco::mujoco)

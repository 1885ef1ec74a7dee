# The MuJoCo plant: MJCF export, the MuJoCo loop and its comparison with the analytic plant; with
# VISFORCE_WITH_URDF also the plant of a URDF arm (the chain layer's loop on MuJoCo's model) and the
# three-dimensional loop's (the spatial layer's).
set(mujoco_sources mjcf.cpp handlers.cpp model.cpp loop_parts.cpp loop.cpp sampled_loop.cpp comparison.cpp)
set(mujoco_public visforce::core visforce::sim visforce::io)
if(VISFORCE_WITH_URDF)
  list(APPEND mujoco_sources urdf_mjcf.cpp chain_model.cpp urdf_loop.cpp urdf_comparison.cpp spatial_model.cpp
       spatial_mujoco_loop.cpp spatial_comparison.cpp)
  list(APPEND mujoco_public visforce::robot visforce::chain visforce::spatial)
endif()
visforce_layer(mujoco
  SOURCES ${mujoco_sources}
  PUBLIC ${mujoco_public}
  PRIVATE mujoco::mujoco)

# The paper's loop on a planar serial arm of any number of joints, loaded from URDF: the task
# quantities, the controller (19), (26), the closed loop and its simulation (docs/planar-chain.md).
visforce_layer(chain
  SOURCES planar_chain.cpp chain_controller.cpp chain_loop.cpp chain_simulation.cpp chain_scenario.cpp
          chain_dissipation.cpp chain_two_channel.cpp chain_certificate.cpp chain_certify.cpp
          chain_sampled_controller.cpp chain_sampled_simulation.cpp
  PUBLIC visforce::robot visforce::sim
  PRIVATE Boost::boost)

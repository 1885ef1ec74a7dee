# Parameter sweeps: grids and random draws, a journal to resume, shards and their merge; with
# VISFORCE_WITH_URDF also over a URDF arm, whose certificate is the chain layer's.
set(sweep_private TBB::tbb yaml-cpp)
if(VISFORCE_WITH_URDF)
  list(APPEND sweep_private visforce::chain)
endif()
visforce_layer(sweep
  SOURCES spec.cpp draws.cpp columns.cpp journal.cpp lock.cpp run.cpp merge.cpp text.cpp
  PUBLIC visforce::io visforce::sim visforce::analysis visforce::run
  PRIVATE ${sweep_private})

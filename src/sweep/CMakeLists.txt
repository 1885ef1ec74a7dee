# Parameter sweeps: grids and random draws, a journal to resume, shards and their merge.
visforce_layer(sweep
  SOURCES spec.cpp draws.cpp columns.cpp journal.cpp lock.cpp run.cpp merge.cpp text.cpp
  PUBLIC visforce::io visforce::sim visforce::analysis visforce::run
  PRIVATE TBB::tbb yaml-cpp)

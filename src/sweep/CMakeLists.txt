# Parameter sweeps: grids and random draws, a journal to resume, shards and their merge.
visforce_layer(sweep
  SOURCES sweep.cpp
  PUBLIC visforce::io visforce::sim visforce::analysis visforce::run
  PRIVATE TBB::tbb)

"""Parameter studies: grids of distances and costs, executed on a process pool or Dask."""

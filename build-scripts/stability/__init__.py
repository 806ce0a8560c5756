"""The stability map of the tool-tip tracking law, with and without swing damping (issue 7).

- `grid`: the sweep's points (law, k, b, c, d3) and the small and full grids;
- `metrics`: the figures of merit of one tracking run (escape time, tracking RMS error and
  residual swing over the late window), the same definitions as the Rust model core's
  `quadtool_analysis::run_tracking`;
- `task`: one self-contained task: one co-simulation of the tracking scenario through the FMUs
  in a co-simulation engine (ssp-master, libcosim or FMPy), on whatever Dask worker runs it;
- `sweep`: the sweep on Dask (a LocalCluster, or a user's scheduler), the CSV;
- `plot`: out/stability_map.png.

The command is build-scripts/stability_map.py.
"""

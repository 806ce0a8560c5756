"""The Monte Carlo over the paper's uncertainty (issue 13; docs/design.md, section 5).

- `draws`: draw i of seed S (the controllers' estimates, the start), from (S, i) alone; the three
  cases every draw runs and their scenarios;
- `task`: one self-contained task: one (draw, case) co-simulation in an engine, one CSV row;
- `sweep`: the sweep on Dask (`quadtool_scenarios.cluster`), the CSV appended row by row;
- `report`: monte_carlo.md (medians, 5/95 %, escape fractions with Wilson intervals) and
  monte_carlo.png.

The command is build-scripts/monte_carlo.py.
"""

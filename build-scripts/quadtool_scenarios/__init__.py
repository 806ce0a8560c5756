"""The paper's scenarios as SSP systems, run in FMPy and libcosim (issue 4).

- `definition`: the scenarios, defined once (components, values, connections);
- `ssp`: the SSP 1.0 writer (and XSD check);
- `engines`: run an `.ssp` unchanged in FMPy (`simulate_ssp`) or libcosim (`from_ssp_file`);
- `analysis`: the figures of merit the summary and the tests share;
- `figures`, `summary`: the paper's figures and out/summary.md;
- `main`: the main job's run (build-scripts/run_scenarios.py).

See docs/scenarios.md.
"""

"""Reports of runs: plots (matplotlib), a 3D replay (plotly) and an index page."""

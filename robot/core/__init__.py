"""What every layer shares, free of simulator, camera pipeline and planner: the view grid, the
NAO's body and camera, scenarios, full-map grids and the view's floor geometry."""

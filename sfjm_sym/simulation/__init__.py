"""Stage 6, simulation: the schemes (implementable, paper, baselines) in closed loop and the fixed-step simulator."""

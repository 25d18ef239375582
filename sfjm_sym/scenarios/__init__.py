"""Stage 5, scenarios: piecewise signals and the TOML scenario files of Sec. IV (Case 1, Case 2)."""

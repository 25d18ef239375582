"""Studies over many runs: the non-causal optimum, held-out reference frequencies, the sliding-surface search."""

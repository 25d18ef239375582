"""Robustness campaigns: sampled faulty, noisy, off-nominal runs of the schemes and the statistics of their results."""

"""Benchmarks: the paper's experiments and the speed targets, each reported as ratios."""

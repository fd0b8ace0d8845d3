"""Benchmark suite for pointwise_lio: simulate (cached) -> run_bag -> evaluate -> figures, report.

Entry point: scripts/benchmark (pwlio_bench.cli.main). numpy, matplotlib (Agg) and yaml only.
"""

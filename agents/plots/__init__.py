"""Figures of the benchmark suite's report (matplotlib, Agg backend)."""

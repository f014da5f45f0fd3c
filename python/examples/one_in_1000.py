"""The 1-in-1000 landing load of the quick-start campaign, from Python.

Run from the repository root: python3 python/examples/one_in_1000.py
"""

import touchdown

# The quick-start campaign with fewer cases; the results go to results/quick-start.
result = touchdown.run("campaigns/naca1154-monte-carlo.toml", cases=20_000, device="cpu", out="results/quick-start")

# The load exceeded once in 1000 landings (weighted where the campaign is importance-sampled).
load_n = result.one_in("peak_ground_force_n", 1000)
print(f"1-in-1000 peak ground force: {load_n / 1e3:.3f} kN")

# The same value as the engine's own statistics, and the cases for any other question.
stats = result.to_pandas("statistics").set_index("metric")
print(f"statistics.parquet p999:     {stats.loc['peak_ground_force_n', 'p999'] / 1e3:.3f} kN")
cases = result.to_pandas()  # or result.to_polars()
print(cases[["sink_rate_mps", "peak_ground_force_n"]].describe())

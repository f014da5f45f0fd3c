"""What pandas, polars and DuckDB read of a touchdown output (tests/it/outputs.rs runs this).

Usage: outputs.py OUTPUT_DIR REFERENCE.md SCRATCH_DIR. Prints one JSON object: for each reader,
the units it reads (the `unit` column of the long-format files, `touchdown.units` of every file),
the `unit` column after a round trip (read, write Parquet, read back), the weighting metadata,
and the weighted 1-in-1000 value of the reference's query for that reader, run as written there.
"""
import json, re, sys

import duckdb
import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq

out, reference, scratch = sys.argv[1:4]
FILES = ["cases", "statistics", "exceedance", "spectrum", "rainflow"]
LONG = ["statistics", "exceedance", "spectrum"]
KEYS = ["touchdown.units", "touchdown.weighted", "touchdown.weighting", "touchdown.effective_sample_size"]

text = open(reference).read().split("### Weighted campaigns")[1].split("\n### ")[0]
python_blocks = re.findall(r"```python\n(.*?)```", text, re.S)
sql_blocks = re.findall(r"```sql\n(.*?)```", text, re.S)
assert len(python_blocks) == 2 and len(sql_blocks) == 1, (len(python_blocks), len(sql_blocks))
here = lambda block: block.replace("DIR/", out + "/")


def run_python(block):
    scope = {}
    exec(here(block), scope)
    return float(scope["q"])


def pairs(metrics, units):
    return sorted(set(zip(metrics, units)))


result = {}

# pandas (its Parquet engine is pyarrow, which also reads the file metadata)
r = {"long_units": {}, "roundtrip_units": {}, "metadata": {}}
for f in FILES:
    path = f"{out}/{f}.parquet"
    kv = pq.read_metadata(path).metadata
    r["metadata"][f] = {k: kv[k.encode()].decode() for k in KEYS if k.encode() in kv}
    if f in LONG:
        df = pd.read_parquet(path)
        r["long_units"][f] = pairs(df["metric"], df["unit"])
        df.to_parquet(f"{scratch}/pandas-{f}.parquet")
        back = pd.read_parquet(f"{scratch}/pandas-{f}.parquet")
        r["roundtrip_units"][f] = pairs(back["metric"], back["unit"])
r["p999"] = run_python(python_blocks[0])
c = pd.read_parquet(f"{out}/cases.parquet", columns=["peak_ground_force_n"]).dropna()
r["unweighted_p999"] = float(np.quantile(c["peak_ground_force_n"], 0.999))
result["pandas"] = r

# polars
r = {"long_units": {}, "roundtrip_units": {}, "metadata": {}}
for f in FILES:
    path = f"{out}/{f}.parquet"
    kv = pl.read_parquet_metadata(path)
    r["metadata"][f] = {k: kv[k] for k in KEYS if k in kv}
    if f in LONG:
        df = pl.read_parquet(path)
        r["long_units"][f] = pairs(df["metric"], df["unit"])
        df.write_parquet(f"{scratch}/polars-{f}.parquet")
        back = pl.read_parquet(f"{scratch}/polars-{f}.parquet")
        r["roundtrip_units"][f] = pairs(back["metric"], back["unit"])
r["p999"] = run_python(python_blocks[1])
result["polars"] = r

# DuckDB
con = duckdb.connect()
r = {"long_units": {}, "roundtrip_units": {}, "metadata": {}}
for f in FILES:
    path = f"{out}/{f}.parquet"
    rows = con.execute("select decode(key), decode(value) from parquet_kv_metadata(?)", [path]).fetchall()
    r["metadata"][f] = {k: v for k, v in rows if k in KEYS}
    if f in LONG:
        r["long_units"][f] = pairs(*zip(*con.execute(f"select metric, unit from '{path}'").fetchall()))
        copy = f"{scratch}/duckdb-{f}.parquet"
        con.execute(f"copy (select * from '{path}') to '{copy}' (format parquet)")
        r["roundtrip_units"][f] = pairs(*zip(*con.execute(f"select metric, unit from '{copy}'").fetchall()))
r["p999"] = con.execute(here(sql_blocks[0])).fetchall()[0][0]
result["duckdb"] = r

print(json.dumps(result))

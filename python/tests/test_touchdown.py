"""The Python package against the CLI of the same build (``TOUCHDOWN_BIN``): the same numbers,
the same errors. Run from the repository root: ``TOUCHDOWN_BIN=target/release/touchdown
python3 -m pytest python/tests``."""

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import touchdown

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("TOUCHDOWN_BIN", str(ROOT / "target" / "release" / "touchdown"))
GEAR = ROOT / "campaigns" / "gears" / "naca1154.toml"
QUICK_START = ROOT / "campaigns" / "naca1154-monte-carlo.toml"
RARE_TAIL = ROOT / "campaigns" / "naca1154-rare-tail.toml"


def cli(*args, check=True):
    done = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"touchdown {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
    return done


def test_the_package_is_built_from_the_commit_of_the_cli():
    version = cli("--version").stdout
    assert f"(commit {touchdown.COMMIT})" in version, (
        f"the package was built from {touchdown.COMMIT}, the CLI says {version!r}: pip install ./python again"
    )


def test_case_returns_the_cli_record():
    record = touchdown.case(GEAR, sink_rate_mps=3.0, strut__discharge_coefficient=0.8)
    expected = json.loads(
        cli("case", GEAR, "--json", "--set", "sink_rate_mps=3.0", "--set", "strut.discharge_coefficient=0.8").stdout
    )
    assert record == expected
    assert record["status"] == "ok" and record["peak_ground_force_n"] > 0


def test_overrides_take_units_and_dotted_keys():
    by_unit = touchdown.case(GEAR, {"sink_rate": "10 ft/s", "strut.discharge_coefficient": 0.8})
    in_si = touchdown.case(GEAR, {"sink_rate_mps": 3.048, "strut.discharge_coefficient": 0.8})
    assert by_unit["sink_rate_mps"] == pytest.approx(3.048, rel=1e-15)
    assert by_unit["peak_ground_force_n"] == pytest.approx(in_si["peak_ground_force_n"], rel=1e-12)


def test_history_is_a_table_with_units(tmp_path):
    record, history = touchdown.case(GEAR, sink_rate_mps=3.0, history=True)
    assert history.num_rows > 10
    assert history.schema.field("ground_force_n").metadata[b"unit"] == b"N"
    assert history.schema.field("t_s").metadata[b"unit"] == b"s"
    assert history.schema.field("upper_accel_g").metadata[b"unit"] == b"gn"
    # The units of `case --history FILE.parquet`, field by field.
    written = tmp_path / "history.parquet"
    cli("case", GEAR, "--set", "sink_rate_mps=3.0", "--history", written)
    on_disk = pq.read_table(written)
    assert on_disk.schema.names == history.schema.names
    for name in history.schema.names:
        assert on_disk.schema.field(name).metadata[b"unit"] == history.schema.field(name).metadata[b"unit"], name
    assert on_disk.select(history.schema.names).cast(history.schema).equals(history)
    ground = history.column("ground_force_n").to_pylist()
    # The recorded steps bracket the peak, which the event finder places between them.
    assert max(ground) <= record["peak_ground_force_n"] * (1 + 1e-12)
    assert max(ground) >= 0.98 * record["peak_ground_force_n"]
    # Time never runs back (an event's instant is recorded before and after its jump).
    t = history.column("t_s").to_pylist()
    assert all(a <= b for a, b in zip(t, t[1:])) and t[-1] == pytest.approx(record["end_time_s"], rel=1e-12)


def test_errors_raise_the_cli_message():
    with pytest.raises(touchdown.InputError) as raised:
        touchdown.case(GEAR, sink_rate_mps=3.0, strut__no_such_key=1.0)
    done = cli("case", GEAR, "--set", "sink_rate_mps=3.0", "--set", "strut.no_such_key=1.0", check=False)
    assert done.returncode == 2
    assert str(raised.value) in done.stderr
    with pytest.raises(touchdown.InputError, match="no-such-gear.toml"):
        touchdown.case(ROOT / "no-such-gear.toml", sink_rate_mps=3.0)
    with pytest.raises(touchdown.InputError, match="device"):
        touchdown.run(QUICK_START, cases=10, device="tpu")
    with pytest.raises(touchdown.InputError, match="precision"):
        touchdown.run(QUICK_START, cases=10, device="cpu", precision="f16")


def test_run_writes_the_cli_output(tmp_path):
    result = touchdown.run(QUICK_START, cases=3000, device="cpu", out=tmp_path / "py")
    cli("run", QUICK_START, "--cases", 3000, "--device", "cpu", "--out", tmp_path / "cli", "--quiet")
    for name in ("cases", "statistics", "exceedance", "spectrum", "rainflow"):
        assert result.table(name).equals(pq.read_table(tmp_path / "cli" / f"{name}.parquet")), name
    assert result.manifest["cases"] == 3000
    assert not result.weighted and result.effective_sample_size == 3000
    stats = result.to_pandas("statistics").set_index("metric")
    for metric in ("peak_ground_force_n", "max_stroke_m", "ground_load_factor"):
        assert result.one_in(metric, 1000) == stats.loc[metric, "p999"]
        assert result.quantile(metric, 0.5) == stats.loc[metric, "p50"]
    frame = result.to_polars()
    assert frame.height == 3000


def test_an_importance_sampled_run_is_weighted(tmp_path):
    result = touchdown.run(RARE_TAIL, cases=4000, device="cpu", out=tmp_path / "tail")
    assert result.weighted
    w = result.cases.column("weight").to_numpy()
    assert result.effective_sample_size == pytest.approx(w.sum() ** 2 / (w * w).sum(), rel=1e-12)
    assert 1 < result.effective_sample_size < 4000
    stats = result.to_pandas("statistics").set_index("metric")
    weighted = result.one_in("peak_ground_force_n", 1000)
    assert weighted == pytest.approx(stats.loc["peak_ground_force_n", "p999"], rel=1e-12)
    # Unweighted, the oversampled tail would give a far larger load.
    plain = result.cases.column("peak_ground_force_n").to_numpy()
    assert sorted(plain)[int(0.999 * (len(plain) - 1))] > 1.5 * weighted


def test_validate_agrees_with_the_cli():
    checks = touchdown.validate()
    summary = cli("validate", check=False).stdout.strip().splitlines()[-1]
    passed = sum(c.passed for c in checks)
    assert summary.startswith(f"{passed} passed, {len(checks) - passed} failed ({len(checks)} checks"), summary
    assert passed == len(checks)
    assert all(math.isfinite(c.computed) or c.tolerance_kind == "holds" for c in checks)


def test_the_documented_example_runs_and_prints_the_engines_value(tmp_path):
    shutil.copytree(ROOT / "campaigns", tmp_path / "campaigns")
    example = ROOT / "python" / "examples" / "one_in_1000.py"
    done = subprocess.run([sys.executable, example], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = dict(line.split(":", 1) for line in done.stdout.splitlines()[:2])
    cli("run", tmp_path / "campaigns" / "naca1154-monte-carlo.toml", "--cases", 20000, "--device", "cpu",
        "--out", tmp_path / "cli", "--quiet")
    stats = pq.read_table(tmp_path / "cli" / "statistics.parquet").to_pandas().set_index("metric")
    engine_kn = f"{stats.loc['peak_ground_force_n', 'p999'] / 1e3:.3f} kN"
    assert lines["1-in-1000 peak ground force"].strip() == engine_kn
    assert lines["statistics.parquet p999"].strip() == engine_kn


def test_the_user_guide_shows_the_example_as_it_is():
    example = (ROOT / "python" / "examples" / "one_in_1000.py").read_text(encoding="utf-8").rstrip("\n")
    guide = (ROOT / "docs" / "user-guide.md").read_text(encoding="utf-8")
    assert f"```python\n{example}\n```" in guide


PIN = ROOT / "campaigns" / "naca1154-pin-optimize.toml"


def test_optimize_gives_the_clis_optimum(tmp_path):
    args = ["--device", "cpu", "--generations", "8", "--seed", "3"]
    cli("optimize", PIN, "--out", tmp_path / "cli", *args)
    result = touchdown.optimize(PIN, tmp_path / "py", "cpu", generations=8, seed=3)
    with open(tmp_path / "cli" / "summary.json", encoding="utf-8") as f:
        expected = json.load(f)
    assert result.summary["optimum"] == expected["optimum"]
    assert (result.gear_file).read_text() == (tmp_path / "cli" / "gear.toml").read_text()
    # The optimised gear file is a gear file: its landing has the optimum's efficiency.
    record = touchdown.case(result.gear_file)
    assert record["strut_efficiency"] == pytest.approx(result.summary["optimum"]["objective"], rel=1e-12)
    with pytest.raises(touchdown.InputError, match="population 2"):
        touchdown.optimize(PIN, tmp_path / "bad", "cpu", population=2)


def test_fit_recovers_the_key_of_a_synthetic_test_as_the_cli_does(tmp_path):
    test = tmp_path / "drop.csv"
    cli("case", GEAR, "--rtol", "1e-10", "--history", test, "--set", "strut.discharge_coefficient=0.85")
    shutil.copy(GEAR, tmp_path / "gear.toml")
    spec = tmp_path / "fit.toml"
    spec.write_text(
        'name = "cd"\ngear = "gear.toml"\n\n[[keys]]\nkey = "strut.discharge_coefficient"\n\n'
        '[[tests]]\ncsv = "drop.csv"\nsink_rate = "11.63 ft/s"\nchannels = ["ground_force", "stroke"]\n'
    )
    cli("fit", spec, "--out", tmp_path / "cli")
    result = touchdown.fit(spec, tmp_path / "py")
    with open(tmp_path / "cli" / "fit.json", encoding="utf-8") as f:
        assert result.result == json.load(f)
    assert result.values["strut.discharge_coefficient"] == pytest.approx(0.85, rel=1e-4)
    assert result.standard_errors["strut.discharge_coefficient"] > 0
    assert result.gear_file.name == "naca1154-fitted.toml"
    with pytest.raises(touchdown.InputError, match="keys.0.key"):
        spec.write_text(spec.read_text().replace("discharge_coefficient", "dischage_coefficient"))
        touchdown.fit(spec, tmp_path / "bad")

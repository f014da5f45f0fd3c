"""touchdown from Python: one landing, a Monte Carlo campaign, the design loop (a metering pin
optimised, gear keys fitted to drop tests), the validation suite.

The numbers are the CLI's: every function calls the same engine entry points as ``touchdown case``,
``touchdown run``, ``touchdown optimize``, ``touchdown fit`` and ``touchdown validate``, and raises the CLI's error messages as exceptions
(:class:`InputError` where the CLI exits with 2, :class:`CheckFailed` for 1,
:class:`RuntimeFailure` for 3). Units are SI, as in the CLI's outputs.

>>> import touchdown
>>> touchdown.case("campaigns/gears/naca1154.toml", sink_rate_mps=3.0)["peak_ground_force_n"]
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional, Union

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from . import _native
from ._native import CheckFailed, InputError, RuntimeFailure, TouchdownError

__all__ = [
    "case",
    "run",
    "open_output",
    "optimize",
    "fit",
    "validate",
    "Output",
    "Optimisation",
    "Fit",
    "Check",
    "TouchdownError",
    "InputError",
    "CheckFailed",
    "RuntimeFailure",
    "__version__",
    "COMMIT",
]

__version__: str = _native.__version__
#: The commit the native module was built from (as ``touchdown --version`` shows it).
COMMIT: str = _native.COMMIT

PathLike = Union[str, "os.PathLike[str]"]

# The result files of a campaign output directory (docs/reference.md, Outputs).
_TABLES = ("cases", "statistics", "exceedance", "spectrum", "rainflow")


def _assignment(key: str, value: Any) -> str:
    """One ``KEY=VALUE`` override as ``--set`` takes it: numbers in SI, strings with their unit."""
    if isinstance(value, bool):
        raise InputError(f"override {key}: give a number or a quantity with its unit, not {value!r}")
    return f"{key}={value}"


def case(
    gear: PathLike,
    overrides: Optional[Mapping[str, Any]] = None,
    *,
    history: bool = False,
    **keys: Any,
):
    """Simulate one landing of the gear file ``gear``, as ``touchdown case --json`` does.

    Gear keys are overridden as with ``--set``: ``overrides`` maps keys with dots
    (``{"strut.discharge_coefficient": 0.8}``); keyword arguments take keys without dots
    (``sink_rate_mps=3.0``), or with ``__`` for each dot (``strut__discharge_coefficient=0.8``).
    A number is in SI units; a string carries its unit (``"10 ft/s"``).

    Returns the ``case --json`` record as a dict (metrics in SI, ``None`` where a metric does not
    apply); with ``history=True`` a pair ``(record, table)``, the time history as a
    :class:`pyarrow.Table` whose columns carry their unit in the field metadata (``unit``).
    """
    assignments = [_assignment(k, v) for k, v in (overrides or {}).items()]
    assignments += [_assignment(k.replace("__", "."), v) for k, v in keys.items()]
    record_json, columns = _native.case(os.fspath(gear), assignments, history)
    record = json.loads(record_json)
    if not history:
        return record
    fields = [pa.field(name, pa.float64(), nullable=False, metadata={"unit": unit}) for name, unit, _ in columns]
    table = pa.Table.from_arrays([pa.array(values, pa.float64()) for *_, values in columns], schema=pa.schema(fields))
    return record, table


def run(
    campaign: PathLike,
    cases: Optional[int] = None,
    device: str = "auto",
    out: Optional[PathLike] = None,
    *,
    seed: Optional[int] = None,
    adapter: Optional[str] = None,
    precision: str = "f32",
) -> "Output":
    """Run the campaign file ``campaign`` as ``touchdown run`` does, without progress output.

    ``cases`` and ``seed`` replace the campaign's; ``device`` is ``"auto"``, ``"gpu"`` or
    ``"cpu"``; ``adapter`` picks a GPU adapter by a substring of its name; ``precision`` is the
    GPU path's float type, ``"f32"`` or ``"f64"`` (an adapter with f64, as ``--precision``;
    the CPU path is f64 whatever it says). The results go to
    ``out``, by default ``output/<campaign name>`` as for the CLI; an interrupted run resumes.
    Returns the finished output directory as an :class:`Output`.
    """
    out_arg = None if out is None else os.fspath(out)
    directory = _native.run(os.fspath(campaign), cases, seed, device, adapter, out_arg, precision)
    return Output(Path(directory))


def open_output(directory: PathLike) -> "Output":
    """A finished campaign output directory (one that ``touchdown run`` or :func:`run` wrote)."""
    path = Path(directory)
    if not (path / "manifest.json").is_file():
        raise InputError(f"{path}: not a campaign output (no manifest.json)")
    return Output(path)


class Output:
    """A finished campaign output: its manifest and its Parquet files as pyarrow tables.

    ``cases``, ``statistics``, ``exceedance``, ``spectrum`` and ``rainflow`` are read on first
    use. Where the campaign is importance-sampled (:attr:`weighted`), each case carries its
    ``weight``, and :meth:`quantile` and :meth:`one_in` apply it, as the engine's statistics do.
    """

    def __init__(self, directory: Path):
        self.dir = directory
        with open(directory / "manifest.json", encoding="utf-8") as f:
            self.manifest: dict = json.load(f)
        self._tables: dict = {}

    def __repr__(self) -> str:
        return f"touchdown.Output({str(self.dir)!r}, cases={self.cases.num_rows}, weighted={self.weighted})"

    def table(self, name: str) -> pa.Table:
        """The output file ``<name>.parquet`` as a pyarrow table."""
        if name not in _TABLES:
            raise InputError(f"{self.dir}: no table {name!r}: give one of {', '.join(_TABLES)}")
        if name not in self._tables:
            self._tables[name] = pq.read_table(self.dir / f"{name}.parquet")
        return self._tables[name]

    cases = property(lambda self: self.table("cases"), doc="cases.parquet: a row per case.")
    statistics = property(lambda self: self.table("statistics"), doc="statistics.parquet.")
    exceedance = property(lambda self: self.table("exceedance"), doc="exceedance.parquet.")
    spectrum = property(lambda self: self.table("spectrum"), doc="spectrum.parquet.")
    rainflow = property(lambda self: self.table("rainflow"), doc="rainflow.parquet.")

    @property
    def weighted(self) -> bool:
        """Whether the cases carry importance-sampling weights (a ``weight`` column)."""
        return "weight" in self.cases.schema.names

    @property
    def effective_sample_size(self) -> float:
        """Kish's effective sample size of a weighted campaign, (sum w)^2 / sum w^2, from the
        manifest; the number of cases of an unweighted one."""
        ess = self.manifest.get("effective_sample_size")
        return float(self.cases.num_rows if ess is None else ess)

    def to_pandas(self, name: str = "cases"):
        """A table as a pandas DataFrame (needs pandas)."""
        return self.table(name).to_pandas()

    def to_polars(self, name: str = "cases"):
        """A table as a polars DataFrame (needs polars)."""
        import polars

        return polars.from_arrow(self.table(name))

    def quantile(self, metric: str, p: float) -> float:
        """The ``p`` quantile of ``metric`` over the cases where it has a value, weighted where
        the campaign is importance-sampled: the definition of statistics.parquet's ``p*``
        columns (docs/reference.md, Outputs), so ``quantile(m, 0.999)`` is its ``p999``."""
        cases = self.cases
        if metric not in cases.schema.names:
            raise InputError(f"{self.dir}: cases.parquet has no metric {metric!r}")
        values = cases.column(metric).to_numpy(zero_copy_only=False).astype(float)
        weights = cases.column("weight").to_numpy(zero_copy_only=False).astype(float) if self.weighted else None
        keep = ~np.isnan(values)
        if weights is not None:
            keep &= ~np.isnan(weights)
        values = values[keep]
        if values.size == 0:
            raise InputError(f"{self.dir}: metric {metric!r} has no values")
        if weights is None:
            return _quantile(np.sort(values), p)
        weights = weights[keep]
        order = np.lexsort((weights, values))
        return _weighted_quantile(values[order], weights[order], p)

    def one_in(self, metric: str, landings: float = 1000) -> float:
        """The value of ``metric`` exceeded once in ``landings`` landings: the quantile at
        1 - 1/landings (``one_in(m, 1000)`` is statistics.parquet's ``p999``)."""
        return self.quantile(metric, 1.0 - 1.0 / landings)


def _quantile(x: np.ndarray, p: float) -> float:
    """The engine's type-7 quantile of sorted ``x``, in its order of operations (numpy's
    ``linear`` method is the same estimator but may differ in the last bit)."""
    h = (x.size - 1) * p
    lo = int(np.floor(h))
    hi = min(lo + 1, x.size - 1)
    return float(x[lo] + (h - lo) * (x[hi] - x[lo]))


def _weighted_quantile(x: np.ndarray, w: np.ndarray, p: float) -> float:
    """The engine's weighted quantile of sorted ``x``: order statistic k sits at (weight below
    it) / (total weight - the last weight), linear between."""
    n = x.size
    cumulative = np.cumsum(w)  # summed in order, as the engine sums
    span = cumulative[-1] - w[-1]
    if n == 1 or span <= 0:
        return float(x[-1])
    below = np.concatenate(([0.0], cumulative[:-1]))
    k = int(np.searchsorted(below[1:], p * span, side="left"))
    if k >= n - 1:
        return float(x[-1])
    t = (p * span - below[k]) / w[k] if w[k] > 0 else 0.0
    return float(x[k] + t * (x[k + 1] - x[k]))


@dataclass(frozen=True)
class Optimisation:
    """A finished ``touchdown optimize``: its output directory (``gear.toml``, ``history.csv``,
    the plots, ``report.html``) and ``summary.json`` as a dict."""

    dir: Path
    summary: dict

    @property
    def gear_file(self) -> Path:
        """The optimised gear file, which :func:`case` takes."""
        return self.dir / "gear.toml"


def optimize(
    file: PathLike,
    out: Optional[PathLike] = None,
    device: str = "auto",
    *,
    seed: Optional[int] = None,
    population: Optional[int] = None,
    generations: Optional[int] = None,
    adapter: Optional[str] = None,
    precision: str = "f32",
) -> Optimisation:
    """Run the optimisation file ``file`` as ``touchdown optimize`` does, without progress output.

    ``precision`` is the GPU path's float type, as for :func:`run`. ``seed``, ``population``
    and ``generations`` replace the file's ``[search]`` values; the
    outputs go to ``out``, by default ``output/<name>``. Where no candidate meets the
    constraints, the outputs are written and :class:`CheckFailed` is raised, as the CLI exits 1.
    """
    out_arg = None if out is None else os.fspath(out)
    directory = Path(
        _native.optimize(os.fspath(file), out_arg, device, adapter, seed, population, generations, precision)
    )
    with open(directory / "summary.json", encoding="utf-8") as f:
        return Optimisation(directory, json.load(f))


@dataclass(frozen=True)
class Fit:
    """A finished ``touchdown fit``: its output directory (the fitted gear file,
    ``residuals.csv``, the overlay plots) and ``fit.json`` as a dict (:attr:`result`)."""

    dir: Path
    result: dict

    @property
    def values(self) -> dict:
        """Each fitted key's value, in the key's unit (``fit.json``'s ``keys``)."""
        return {k["key"]: k["value"] for k in self.result["keys"]}

    @property
    def standard_errors(self) -> dict:
        """Each fitted key's standard error (``None`` where the tests do not identify it)."""
        return {k["key"]: k["standard_error"] for k in self.result["keys"]}

    @property
    def gear_file(self) -> Path:
        """The fitted gear file, which :func:`case` takes."""
        return next(self.dir.glob("*-fitted.toml"))


def fit(
    file: PathLike,
    out: Optional[PathLike] = None,
    device: str = "auto",
    *,
    adapter: Optional[str] = None,
) -> Fit:
    """Fit the keys of the fit file ``file`` to its drop tests as ``touchdown fit`` does.

    ``device`` is ``"auto"`` or ``"cpu"`` (the CPU path) or ``"gpu"`` (the candidates' landings
    on the adapter whose name contains ``adapter``); the outputs go to ``out``, by default
    ``output/<name>-fit``.
    """
    out_arg = None if out is None else os.fspath(out)
    directory = Path(_native.fit(os.fspath(file), out_arg, device, adapter))
    with open(directory / "fit.json", encoding="utf-8") as f:
        return Fit(directory, json.load(f))


@dataclass(frozen=True)
class Check:
    """One check of the validation suite (``touchdown validate``)."""

    case: str
    quantity: str
    expected: float
    computed: float
    source: str
    tolerance_kind: str
    tolerance: Optional[float]
    passed: bool


def validate(raise_on_failure: bool = False) -> list:
    """Run the validation suite from the source reports; a :class:`Check` per check. With
    ``raise_on_failure``, a failed check raises :class:`CheckFailed`, as the CLI exits 1."""
    checks = [Check(*row) for row in _native.validate()]
    failed = [c for c in checks if not c.passed]
    if raise_on_failure and failed:
        raise CheckFailed(f"{len(failed)} validation check(s) failed: " + "; ".join(
            f"{c.case} {c.quantity}" for c in failed[:5]))
    return checks

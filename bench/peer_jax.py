#!/usr/bin/env python3
"""Peer benchmark: touchdown against JAX + diffrax on the same landing cases, in one run.

What it does, in this order:

1. Reads the gear file (default ``campaigns/gears/naca1154-regime1.toml``: the NACA Report 1154
   drop-test gear of ``naca1154.toml`` with its regime-1 tire, elastic) with ``tomllib`` and
   converts its quantities to SI by touchdown's unit rules (``lb`` is a pound-mass under
   ``[mass]`` and a pound-force elsewhere). A gear that uses a part of touchdown's model this
   peer does not implement (bearing or seal friction, a metering pin, an inclined strut, tire
   hysteresis or several tire regimes, forward speed, a wing mode, fore-aft compliance, a ground
   profile, another discharge law, a snubber, a rebound orifice) is refused with exit 2.
2. Draws N cases with a fixed seed (numpy's PCG64): lift factor uniform in [0.67, 1.0] of the
   weight, sink rate uniform in [1, 4.5] m/s, forward speed 0 (the peer workload).
   Writes them as a touchdown cases file (CSV, every value written with 17 significant digits,
   so that both engines read the same doubles) and a campaign file with ``cases_file``.
3. Runs ``touchdown run`` on that campaign end to end, once with ``--device cpu`` and once with
   ``--device gpu`` when ``touchdown adapters`` lists an adapter, timing the whole command
   (process start, reading the cases, integration, Parquet, statistics, manifest). Reads the
   peaks back from ``cases.parquet`` with pyarrow. A non-zero exit, a row count other than N or
   case ids other than 0..N-1, or inputs other than those drawn, stop the script with exit 1.
4. Solves the same cases with JAX + diffrax (float64; ``Tsit5``, ``PIDController`` with its
   default gains and the same tolerances as touchdown's: rtol 1e-6 and atol = rtol x each
   variable's natural scale, the same longest step 10 ms and first step 0.1 ms), ``jax.vmap``
   over chunks of 500 cases, ``jax.jit``-compiled once ahead of time in each worker process:
   the compile time is reported apart, the steady-state rate excludes it, the total includes
   it. A case that fails in JAX (a diffrax error, too many steps or segments) stops the script.
5. Computes a converged reference on the first M cases (default 200) with
   ``touchdown case --rtol 1e-10 --json`` (one process per case), and prints for peak ground
   force, peak strut force, max stroke and peak upper acceleration the largest and the 99th
   percentile relative error of each engine against it, and how many end times agree. An
   engine more than ``--max-rel-error`` (1e-2) from the reference is exit 1: the engines would
   not be solving the same model.
6. Prints cases/s of each engine and touchdown's end-to-end ratio against JAX, with the load
   average before and after (``os.getloadavg``), and optionally writes all figures as JSON.

How the peer models touchdown's equations (src/model/forces.rs, strut.rs, tire.rs and the
driver src/solver/landing.rs), for the features this gear uses:

* State (z1, z2, v1, v2): upper- and lower-mass displacement and velocity, positive down, from
  first tire contact. Tire force F_V = k z2^r for z2 > 0 (k = m / d^r). Lift L = K_L (m1 + m2) g.
* Telescoping strut (stroke s = z1 - z2): F_s = F_h + F_a + F_stop with the orifice force
  F_h = rho A_h^3 s' |s'| / (2 (C_d A_n)^2), the polytropic air spring
  F_a = A_a (p0 (1 - A_a s / V0)^-n - p_atm) in closed form (touchdown integrates the same law
  as a state variable, dq/dt = n q A_a s' / V; the two are the same equation), and the end stop
  beyond the maximum stroke (spring, with damping ramped over the first 1 % of the stroke, never
  pulling); m1 z1'' = m1 g - L - F_s, m2 z2'' = m2 g + F_s - F_V. Bearing friction is zero in
  this gear, so the friction solve of touchdown reduces to this.
* Locked strut (before breakout, and after top-out): one rigid body, z1'' = z2'' =
  g - (L + F_V) / (m1 + m2).
* The discrete switches are diffrax events (``diffrax.Event``, each function with its
  direction), and the solve is restarted after each one inside a ``lax.while_loop`` over
  segments, as one does in diffrax. diffrax stops at the end of the step in which an event
  function changed sign, and the crossing is then located on that step's dense output by the
  Illinois variant of regula falsi, touchdown's own root finder: diffrax's root finding with
  ``optimistix.Newton`` did not converge on grazing lift-offs (the tire leaving the ground and
  coming back within one step: 9 of 20,000 cases failed). The events: breakout (the force the
  lock must carry rises through the air preload), top-out (the stroke falls through 0: the strut
  locks with the momentum-conserving common velocity, a plastic impact), lift-off and touchdown
  (z2 through 0), the end of the rebound (the upper mass's velocity rising through 0 with the
  tire on the ground: the case ends, touchdown's ``rebound`` end), and the end stop (a kink).
  A touchdown after the sixth contact ends the case (touchdown's impact limit, 5), and so does
  the 2 s time limit. A flight with the strut locked at top-out is taken in one exact step, as
  touchdown does (``exact_flights``), so that the peer does not integrate parabolas. The
  upper mass's first lowest point, which touchdown locates to arm the rebound's end, needs no
  event here: a rising crossing of v1 through 0 always follows it.
* Peaks, as touchdown tracks them: each accepted step is sampled at its middle (on its dense
  output) and its end, and each local maximum among the samples is refined by the vertex of the
  parabola through it and its two neighbours (touchdown then evaluates the model at the vertex;
  the peer takes the parabola's value). The tracker lives in the state of a solver that wraps
  ``Tsit5`` (diffrax keeps a solver state only when the step is accepted), a few numbers per
  case. The usual ``SaveAt(steps=True)`` buffer was tried first and dropped: under ``vmap`` a
  while loop's whole carry is selected at every step, so the buffer slows every step (measured
  on one loaded core, 500 cases: 780 cases/s with 1,024 saved steps a segment against 1,220
  with this tracker; 353 in a whole run with diffrax's default 4,096).

What is timed for JAX: ``--jax-workers`` processes (default one per core, since touchdown runs
on every core; ``--jax-workers 1`` is the single-process setup), each of which imports JAX,
compiles once and then waits; the steady state is timed from the moment every worker has
compiled to the last result, the cases copied in and the peaks copied out to numpy. The total
is timed from the start of the workers. One process with two XLA host devices (``pmap`` or
``shard_map``) was tried and fails inside optimistix/lineax, hence processes. JAX writes no
files and computes no statistics; touchdown's end-to-end time includes both, so the ratio is
conservative for touchdown.

Usage (``bench/peer_jax.sh`` makes the virtual environment and runs this file):

    bench/peer_jax.sh --cases 20000 --touchdown target/release/touchdown
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

REPO = Path(__file__).resolve().parent.parent

# ---------------------------------------------------------------------------------------------
# Units: touchdown's rules (src/units.rs, src/gear/quantity.rs), for the units a gear file uses.

G = 9.80665
FT = 0.3048
INCH = 0.0254
LB = 0.45359237
LBF = LB * G
SLUG = LBF / FT

UNITS = {
    "m": 1.0, "mm": 1e-3, "cm": 1e-2, "in": INCH, "ft": FT, "s": 1.0, "ms": 1e-3,
    "kg": 1.0, "g": 1e-3, "lbm": LB, "slug": SLUG, "N": 1.0, "kN": 1e3, "lbf": LBF,
    "kip": 1e3 * LBF, "Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "bar": 1e5, "psi": LBF / INCH**2,
    "psf": LBF / FT**2, "L": 1e-3, "deg": math.pi / 180.0, "rad": 1.0, "fps": FT,
}


class Refused(Exception):
    """The gear uses a part of the model the peer does not implement (exit 2)."""


def quantity(text, mass: bool = False) -> float:
    """A gear-file value in SI: a number, or "value unit-expression" (`ft^2`, `slug/ft^3`)."""
    if isinstance(text, (int, float)):
        return float(text)
    value, _, expr = text.strip().partition(" ")
    factor, sign, i, expr = 1.0, 1, 0, expr.replace(" ", "")
    while i < len(expr):
        c = expr[i]
        if c in "*/":
            sign = -1 if c == "/" else 1
            i += 1
            continue
        j = i
        while j < len(expr) and expr[j].isalpha():
            j += 1
        name, power = expr[i:j], 1
        if j < len(expr) and expr[j] == "^":
            k = j + 1
            while k < len(expr) and (expr[k].isdigit() or expr[k] == "-"):
                k += 1
            power, j = int(expr[j + 1:k]), k
        if name == "lb":
            f = LB if mass else LBF
        elif name in UNITS:
            f = UNITS[name]
        else:
            raise Refused(f"unit {name!r} in {text!r} is not known to this script")
        p = sign * power
        for _ in range(abs(p)):  # repeated products, as Rust's powi
            factor = factor * f if p > 0 else factor / f
        sign, i = 1, j
    return float(value) * factor


def read_gear(path: Path) -> dict:
    """The gear's parameters in SI, refusing what the peer does not model."""
    g = tomllib.loads(path.read_text())
    mass, st, tire = g["mass"], g["strut"], g["tire"]
    unsupported = [k for k in ("wing", "fore_aft", "ground") if k in g]
    for key in ("metering_pin", "extension_orifice_area", "discharge_law", "snubber", "seal_friction",
                "upper_bearing_fit_force", "lower_bearing_fit_force", "extension_discharge_coefficient"):
        if key in st:
            unsupported.append(f"strut.{key}")
    for key in ("upper_bearing_friction", "lower_bearing_friction", "upper_bearing_static_friction",
                "lower_bearing_static_friction"):
        if float(st.get(key, 0.0)) != 0.0:
            unsupported.append(f"strut.{key} (friction)")
    if quantity(st.get("inclination", "0 deg")) != 0.0:
        unsupported.append("strut.inclination (inclined strut)")
    if tire.get("model") != "power_law" or len(tire["loading"]) != 1 or "hysteresis" in tire:
        unsupported.append("tire (only one power-law regime, elastic)")
    if quantity(g.get("landing", {}).get("forward_speed", 0.0)) != 0.0:
        unsupported.append("landing.forward_speed (spin-up)")
    if unsupported:
        raise Refused("the peer does not model " + ", ".join(unsupported))
    m1, m2 = quantity(mass["upper"], mass=True), quantity(mass["lower"], mass=True)
    max_stroke = quantity(st["max_stroke"])
    p_atm = quantity(st.get("atmospheric_pressure", "101325 Pa"))
    p0 = quantity(st["air_pressure"])
    if st["air_pressure_reference"] == "gauge":
        p0 += p_atm
    d = quantity(tire["diameter"])
    seg = tire["loading"][0]
    k_stop = quantity(st["end_stop_stiffness"]) if "end_stop_stiffness" in st else 1000.0 * (m1 + m2) * G / max_stroke
    c_stop = quantity(st["end_stop_damping"]) if "end_stop_damping" in st else math.sqrt(k_stop * m2)
    return {
        "name": g["name"], "m1": m1, "m2": m2,
        "a_h": quantity(st["hydraulic_area"]), "a_a": quantity(st["pneumatic_area"]),
        "a_n": quantity(st["orifice_area"]), "cd": float(st["discharge_coefficient"]),
        "rho": quantity(st["oil_density"]), "v0": quantity(st["air_volume"]), "p0": p0, "p_atm": p_atm,
        "n": float(st["polytropic_exponent"]), "max_stroke": max_stroke, "k_stop": k_stop, "c_stop": c_stop,
        "tire_k": quantity(seg["coefficient"]) / d ** float(seg["exponent"]), "tire_r": float(seg["exponent"]),
    }


# ---------------------------------------------------------------------------------------------
# The JAX + diffrax peer.

RTOL = 1e-6           # touchdown's default tolerance, which a campaign cannot change yet (no [solver])
MAX_IMPACTS = 5       # touchdown's SolverOptions::max_impacts
MAX_TIME_S = 2.0      # touchdown's SolverOptions::max_time_s
MAX_STEP_S = 1e-2     # touchdown's SolverOptions::max_step_s
FIRST_STEP_S = 1e-4   # touchdown's first step
MIN_AIR_VOLUME_RATIO = 1e-3
MAX_SEGMENTS = 64     # segments between events per case; more is a failure, reported
METRICS = ("peak_ground_force_n", "peak_strut_force_n", "max_stroke_m", "peak_upper_accel_g")


def build_peer(gp: dict, rtol: float, chunk: int, max_steps: int):
    """The jitted function (sink[chunk], lift[chunk]) -> peaks, end times, steps, failures."""
    import jax
    import jax.numpy as jnp
    import diffrax
    import optimistix as optx

    jax.config.update("jax_enable_x64", True)
    m1, m2 = gp["m1"], gp["m2"]
    mt = m1 + m2
    a_h, a_a, a_n, cd, rho = gp["a_h"], gp["a_a"], gp["a_n"], gp["cd"], gp["rho"]
    v0, p0, p_atm, n_poly = gp["v0"], gp["p0"], gp["p_atm"], gp["n"]
    s_max, k_stop, c_stop = gp["max_stroke"], gp["k_stop"], gp["c_stop"]
    tire_k, tire_r = gp["tire_k"], gp["tire_r"]
    orifice = rho * a_h**3 / (2.0 * (cd * a_n) ** 2)
    f_air0 = a_a * (p0 - p_atm)  # the air force at full extension, where the strut locks

    def forces(y, lift, locked):
        z1, z2, v1, v2 = y[0], y[1], y[2], y[3]
        s, sdot = z1 - z2, v1 - v2
        fv = jnp.where(z2 > 0.0, tire_k * jnp.exp(tire_r * jnp.log(jnp.where(z2 > 0.0, z2, 1.0))), 0.0)
        a_lock = G - (lift + fv) / mt
        f_lock = m1 * G - lift - m1 * a_lock
        ratio = jnp.maximum(1.0 - a_a * s / v0, MIN_AIR_VOLUME_RATIO)
        f_air = a_a * (p0 * jnp.exp(-n_poly * jnp.log(ratio)) - p_atm)
        pen = s - s_max
        ramp = jnp.minimum(pen / (0.01 * s_max), 1.0)
        f_stop = jnp.where(pen > 0.0, jnp.maximum(k_stop * pen + ramp * c_stop * sdot, 0.0), 0.0)
        f_free = orifice * sdot * jnp.abs(sdot) + f_air + f_stop
        f_s = jnp.where(locked, f_lock, f_free)
        a1 = jnp.where(locked, a_lock, (m1 * G - lift - f_free) / m1)
        a2 = jnp.where(locked, a_lock, G + (f_free - fv) / m2)
        return fv, f_s, s, a1, a2, f_lock

    def rhs(t, y, args):
        lift, locked, _ = args
        _, _, _, a1, a2, _ = forces(y, lift, locked)
        return jnp.stack([y[2], y[3], a1, a2])

    def metrics(t, y, args):
        lift, locked, _ = args
        fv, f_s, s, a1, _, _ = forces(y, lift, locked)
        return jnp.stack([fv, f_s, s, -a1 / G])

    # Event functions, all at once; a disarmed one holds a constant of the sign that never
    # crosses. Each is a sign change in its direction (True rising, False falling).
    EV = ("lift_off", "touchdown", "top_out", "breakout", "rebound", "stop_in", "stop_out")
    RISING = (False, True, False, True, True, True, False)

    def event_values(y, args):
        lift, locked, contact = args
        s = y[0] - y[1]
        f_lock = forces(y, lift, locked)[5]
        return jnp.stack([
            jnp.where(contact, y[1], 1.0),                         # tire off the ground
            jnp.where(contact, -1.0, y[1]),                        # tire on the ground
            jnp.where(locked, 1.0, s),                             # stroke back to 0: lock
            jnp.where(locked, (f_lock - f_air0) / (mt * G), -1.0),  # lock force beyond the air's
            jnp.where(contact, y[2], -1.0),                        # top of the rebound
            jnp.where(locked, -1.0, s - s_max),                    # into the end stop
            jnp.where(locked, 1.0, s - s_max),                     # out of it
        ])

    def cond_fn(i):
        return lambda t, y, args, **kw: event_values(y, args)[i]

    # No root finder: the solve stops at the end of the step in which a function changed sign,
    # and the crossing is located below (`locate`), on that step's dense output.
    event = diffrax.Event(tuple(cond_fn(i) for i in range(len(EV))), direction=RISING)
    term = diffrax.ODETerm(rhs)

    def locate(last, args, which, active):
        """The crossing of event `which` in the last step, by the Illinois variant of regula
        falsi on its dense output (touchdown's root finder, `ode::find_root`): the time and
        state just past the root."""
        t0, t1, dense = last
        interp = diffrax.Tsit5().interpolation_cls(t0=t0, t1=t1, **dense)
        sel = jax.nn.one_hot(which, len(EV), dtype=jnp.float64)

        def g(theta):
            return jnp.dot(sel, event_values(interp.evaluate(t0 + theta * (t1 - t0)), args))

        def body(c):
            a, b, ga, gb, side, _, k = c
            m = jnp.where(ga != gb, (a * gb - b * ga) / (gb - ga), 0.5 * (a + b))
            m = jnp.where((m > a) & (m < b), m, 0.5 * (a + b))
            gm = g(m)
            same_b = (gm > 0.0) == (gb > 0.0)
            a2, ga2 = jnp.where(same_b, a, m), jnp.where(same_b, jnp.where(side == 1, 0.5 * ga, ga), gm)
            b2, gb2 = jnp.where(same_b, m, b), jnp.where(same_b, gm, jnp.where(side == -1, 0.5 * gb, gb))
            side2 = jnp.where(same_b, 1, -1).astype(jnp.int32)
            hit = gm == 0.0
            return (jnp.where(hit, m, a2), jnp.where(hit, m, b2), ga2, gb2, side2, hit, k + 1)

        def cond(c):
            a, b, _, _, _, hit, k = c
            return (~hit) & (b - a >= 1e-13) & (k < 60)

        c = (jnp.float64(0.0), jnp.float64(1.0), g(0.0), g(1.0), jnp.int32(0), ~active, jnp.int32(0))
        a, b, _, _, _, _, _ = jax.lax.while_loop(cond, body, c)
        te = t0 + b * (t1 - t0)
        return te, interp.evaluate(te)

    def parabola_vertex(ta, ma, tb, mb, tc, mc):
        """Where the middle sample is a local maximum, the value at the vertex of the parabola
        through the three samples (each metric apart); the middle sample elsewhere."""
        x0, x2 = ta - tb, tc - tb
        ok = (x0 < 0.0) & (x2 > 0.0) & (mb >= ma) & (mb >= mc)
        x0s, x2s = jnp.where(ok, x0, -1.0), jnp.where(ok, x2, 1.0)
        d1, d2 = (mb - ma) / (-x0s), (mc - mb) / x2s
        a = (d2 - d1) / (x2s - x0s)
        b = d1 - a * x0s
        a_neg = jnp.where(a < 0.0, a, -1.0)
        xv = -b / (2.0 * a_neg)
        use = ok & (a < 0.0) & (xv > x0s) & (xv < x2s)
        return jnp.where(use, jnp.maximum(mb - b * b / (4.0 * a_neg), mb), mb)

    def push(tr, t, m):
        """One sample into the tracker: the running maxima and a window of the last two samples."""
        refined = jnp.where(tr["n"] >= 2, parabola_vertex(tr["ta"], tr["ma"], tr["tb"], tr["mb"], t, m), tr["mb"])
        return dict(peaks=jnp.maximum(jnp.maximum(tr["peaks"], refined), m),
                    ta=tr["tb"], ma=tr["mb"], tb=t, mb=m, n=tr["n"] + 1)

    class PeakTracking(diffrax.AbstractAdaptiveSolver, diffrax.AbstractWrappedSolver):
        """Tsit5, tracking the metrics' maxima in its solver state.

        diffrax keeps a solver state only when its step is accepted, so the state sees exactly
        the accepted steps; each is sampled at its middle (on the step's dense output) and end,
        and each local maximum is refined by the vertex of the parabola through it and its two
        neighbours, as touchdown samples and refines. This keeps the peaks in a few numbers per
        case: a `SaveAt(steps=True)` buffer is carried, and under `vmap` selected, whole at every
        step of the loop (see the module's docstring). The state also keeps the tracker as it
        was before the last step, and that step's dense output, for the events (`locate`)."""

        solver: diffrax.AbstractSolver

        @property
        def term_structure(self):
            return self.solver.term_structure

        @property
        def interpolation_cls(self):
            return self.solver.interpolation_cls

        @property
        def term_compatible_contr_kwargs(self):
            return self.solver.term_compatible_contr_kwargs

        def order(self, terms):
            return self.solver.order(terms)

        def strong_order(self, terms):
            return self.solver.strong_order(terms)

        def init(self, terms, t0, t1, y0, args):
            m0 = metrics(t0, y0, args)
            tr = dict(peaks=m0, ta=t0, ma=m0, tb=t0, mb=m0, n=jnp.int32(1))
            last = (t0, t0, dict(y0=y0, y1=y0, k=jnp.zeros((7,) + y0.shape, y0.dtype)))
            return self.solver.init(terms, t0, t1, y0, args), tr, tr, last

        def step(self, terms, t0, t1, y0, args, solver_state, made_jump):
            inner, tr, _, _ = solver_state
            y1, y_err, dense, inner, result = self.solver.step(terms, t0, t1, y0, args, inner, made_jump)
            tm = 0.5 * (t0 + t1)
            ym = self.solver.interpolation_cls(t0=t0, t1=t1, **dense).evaluate(tm)
            tr_new = push(push(tr, tm, metrics(tm, ym, args)), t1, metrics(t1, y1, args))
            return y1, y_err, dense, (inner, tr_new, tr, (t0, t1, dense)), result

        def func(self, terms, t0, y0, args):
            return self.solver.func(terms, t0, y0, args)

    solver = PeakTracking(diffrax.Tsit5())

    def one_case(sink, lift_factor):
        lift = lift_factor * mt * G
        a_fly = G - lift / mt
        atol = rtol * jnp.array([s_max, s_max, jnp.maximum(sink, 0.1), jnp.maximum(sink, 0.1)])
        controller = diffrax.PIDController(rtol=rtol, atol=atol, dtmax=MAX_STEP_S)
        y0 = jnp.array([0.0, 0.0, sink, sink])
        init = dict(
            t=jnp.float64(0.0), y=y0, locked=jnp.bool_(True), contact=jnp.bool_(True),
            impacts=jnp.int32(1), done=jnp.bool_(False), bottomed=jnp.bool_(False),
            peaks=jnp.full(4, -jnp.inf), steps=jnp.int32(0), segments=jnp.int32(0), failed=jnp.bool_(False),
            code=jnp.int32(0),
        )

        def body(c):
            t, y = c["t"], c["y"]
            # A flight with the strut locked at top-out is one exact step (touchdown's exact flight).
            flight = (~c["contact"]) & c["locked"] & (lift_factor < 1.0)
            z, v = y[1], y[2]
            root = jnp.sqrt(jnp.maximum(v * v - 2.0 * a_fly * z, 0.0))
            t_contact = jnp.where(v >= 0.0, -2.0 * z / (v + root), (root - v) / jnp.where(flight, a_fly, 1.0))
            h_fly = jnp.minimum(t_contact, MAX_TIME_S - t)
            dz = v * h_fly + 0.5 * a_fly * h_fly * h_fly
            y_fly = jnp.array([y[0] + dz, y[1] + dz, v + a_fly * h_fly, v + a_fly * h_fly])
            lands = h_fly == t_contact

            # Otherwise integrate to the next event (a zero-length solve for a flight).
            args = (lift, c["locked"], c["contact"])
            t1 = jnp.where(flight | c["done"], t, MAX_TIME_S)
            sol = diffrax.diffeqsolve(
                term, solver, t, t1, FIRST_STEP_S, y,
                args=args,
                saveat=diffrax.SaveAt(t1=True, solver_state=True),
                stepsize_controller=controller,
                event=event,
                max_steps=max_steps,
                throw=False,
            )
            mask = {name: jnp.asarray(m) & ~flight for name, m in zip(EV, sol.event_mask)}
            stopped = jnp.any(jnp.stack(list(mask.values())))
            # The solve stopped at the end of the step where an event function changed sign:
            # locate the crossing in it, and sample that step only up to there.
            _, tr, tr_prev, last = sol.solver_state
            which = jnp.argmax(jnp.stack(list(mask.values())))
            t_ev, y_ev = locate(last, args, which, stopped)
            t_mid = 0.5 * (last[0] + t_ev)
            y_mid = diffrax.Tsit5().interpolation_cls(t0=last[0], t1=last[1], **last[2]).evaluate(t_mid)
            tr_ev = push(push(tr_prev, t_mid, metrics(t_mid, y_mid, args)), t_ev, metrics(t_ev, y_ev, args))
            t_end = jnp.where(flight, t + h_fly, jnp.where(stopped, t_ev, sol.ts[0]))
            y_end = jnp.where(flight, y_fly, jnp.where(stopped, y_ev, sol.ys[0]))
            seg_peaks = jnp.where(stopped, tr_ev["peaks"], tr["peaks"])
            seg_peaks = jnp.where(flight, -jnp.inf, seg_peaks)
            solve_failed = (~flight) & (sol.result != diffrax.RESULTS.successful) & (
                sol.result != diffrax.RESULTS.event_occurred)
            # diffrax reports one event per step, the first in the tuple's order; one that
            # crossed in the same step is caught here from the state (a tire below the ground
            # that is still in contact, a stroke below 0 on a free strut).
            solved = ~flight & ~c["done"]
            lifted = mask["lift_off"] | (solved & c["contact"] & (y_end[1] < -1e-9))
            touched = mask["touchdown"] | (flight & lands) | (solved & ~c["contact"] & (y_end[1] > 1e-9))
            new_contact = jnp.where(touched, True, jnp.where(lifted, False, c["contact"]))
            impacts = c["impacts"] + touched.astype(jnp.int32)
            # Top-out: the strut locks at full extension with the common velocity.
            tops_out = mask["top_out"] | (solved & ~c["locked"] & (y_end[0] - y_end[1] < 0.0))
            v_common = (m1 * y_end[2] + m2 * y_end[3]) / mt
            y_lock = jnp.array([y_end[1], y_end[1], v_common, v_common])
            y_next = jnp.where(tops_out, y_lock, y_end)
            locked = jnp.where(tops_out, True, jnp.where(mask["breakout"], False, c["locked"]))
            any_event = flight | stopped
            done = (
                mask["rebound"] | (impacts > MAX_IMPACTS) | solve_failed
                | (~any_event) | (t_end >= MAX_TIME_S * (1.0 - 1e-12))
            )
            # A sample after the switch, as touchdown samples the state the events leave.
            after = metrics(t_end, y_next, (lift, locked, new_contact))
            peaks = jnp.maximum(jnp.maximum(c["peaks"], seg_peaks), jnp.where(flight, -jnp.inf, after))
            return dict(
                t=t_end, y=y_next, locked=locked, contact=new_contact, impacts=impacts,
                done=done, bottomed=c["bottomed"] | mask["stop_in"], peaks=peaks,
                steps=c["steps"] + jnp.where(flight, 1, sol.stats["num_accepted_steps"]).astype(jnp.int32),
                segments=c["segments"] + 1, failed=c["failed"] | solve_failed,
                code=jnp.where(solve_failed, sol.result._value.astype(jnp.int32), c["code"]),
            )

        def cond(c):
            return (~c["done"]) & (c["segments"] < MAX_SEGMENTS)

        out = jax.lax.while_loop(cond, body, init)
        failed = out["failed"] | ~out["done"]
        return out["peaks"], out["t"], out["steps"], out["segments"], failed, out["bottomed"], out["code"]

    fn = jax.jit(jax.vmap(one_case))
    spec = jax.ShapeDtypeStruct((chunk,), jnp.float64)
    return fn, spec


def run_peer(fn_compiled, sink: np.ndarray, lift: np.ndarray, chunk: int) -> dict:
    """Every case through the compiled function, in chunks (the last one padded)."""
    n = len(sink)
    out = {k: [] for k in ("peaks", "end_time", "steps", "segments", "failed", "bottomed", "code")}
    for i0 in range(0, n, chunk):
        s, l = sink[i0:i0 + chunk], lift[i0:i0 + chunk]
        m = len(s)
        if m < chunk:
            s = np.concatenate([s, np.repeat(s[-1:], chunk - m)])
            l = np.concatenate([l, np.repeat(l[-1:], chunk - m)])
        res = fn_compiled(s, l)
        for k, v in zip(out, res):
            out[k].append(np.asarray(v)[:m])  # np.asarray waits for the result
    return {k: np.concatenate(v) for k, v in out.items()}


def jax_worker(index, gp, rtol, chunk, max_steps, sink, lift, ready, go, results):
    """One JAX process: compile, say so, wait for the start, run its share of the cases."""
    try:
        import jax
        import diffrax
        t0 = time.perf_counter()
        fn, spec = build_peer(gp, rtol, chunk, max_steps)
        compiled = fn.lower(spec, spec).compile()
        ready.put(dict(compile_s=time.perf_counter() - t0, jax=jax.__version__, diffrax=diffrax.__version__))
        go.wait()
        c0, t0 = os.times(), time.perf_counter()
        res = run_peer(compiled, sink, lift, chunk)
        run_s, c1 = time.perf_counter() - t0, os.times()
        results.put(dict(index=index, res=res, run_s=run_s, cpu_s=(c1.user - c0.user) + (c1.system - c0.system)))
    except BaseException as e:  # the parent must not wait for a result that never comes
        ready.put(dict(error=repr(e)))
        results.put(dict(error=repr(e)))
        raise


def run_jax(gp: dict, a, sink: np.ndarray, lift: np.ndarray) -> dict:
    """The cases in `a.jax_workers` processes (contiguous shares), each compiled once; the
    steady state is timed from the moment every worker has compiled to the last result."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    ready, results, go = ctx.Queue(), ctx.Queue(), ctx.Event()
    shares = np.array_split(np.arange(len(sink)), a.jax_workers)
    t_start = time.perf_counter()
    procs = [ctx.Process(target=jax_worker, daemon=True,
                         args=(i, gp, RTOL, a.chunk, a.jax_max_steps, sink[ix], lift[ix], ready, go, results))
             for i, ix in enumerate(shares)]
    for p in procs:
        p.start()

    def collect(q, what):
        got = []
        while len(got) < len(procs):
            try:
                msg = q.get(timeout=1.0)
            except Exception:
                if any(p.exitcode not in (None, 0) for p in procs):
                    die(f"a JAX worker exited {[p.exitcode for p in procs]} before its {what}")
                continue
            if "error" in msg:
                die(f"a JAX worker failed before its {what}: {msg['error']}")
            got.append(msg)
        return got

    info = collect(ready, "compile")
    t_ready = time.perf_counter()
    go.set()
    done = collect(results, "results")
    t_done = time.perf_counter()
    for p in procs:
        p.join()
    # Results come back in the order the workers finish: each share goes back in its place.
    done.sort(key=lambda d: d["index"])
    res = {k: np.concatenate([d["res"][k] for d in done]) for k in done[0]["res"]}
    return dict(res=res, compile_s=max(i["compile_s"] for i in info), ready_s=t_ready - t_start,
                run_s=t_done - t_ready, total_s=t_done - t_start,
                cpu_s=sum(d["cpu_s"] for d in done), jax=info[0]["jax"], diffrax=info[0]["diffrax"])


# ---------------------------------------------------------------------------------------------
# touchdown.

def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def die(msg: str, code: int = 1):
    print(f"peer_jax: error: {msg}", file=sys.stderr)
    sys.exit(code)


def has_adapter(touchdown: str) -> bool:
    r = subprocess.run([touchdown, "adapters"], capture_output=True, text=True)
    return r.returncode == 0 and "backend" in r.stdout


def run_touchdown(touchdown: str, campaign: Path, out: Path, device: str, sink, lift) -> dict:
    """`touchdown run` end to end, timed as a whole; its peaks read back and checked."""
    n = len(sink)
    cmd = [touchdown, "run", str(campaign), "--device", device, "--out", str(out), "--quiet"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        die(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stderr.strip()}")
    table = pq.read_table(out / "cases.parquet")
    if table.num_rows != n:
        die(f"touchdown --device {device} wrote {table.num_rows} cases, the cases file has {n}")
    ids = table.column("case_id").to_numpy()
    if not np.array_equal(ids, np.arange(n)):
        die(f"touchdown --device {device}: case ids are not 0..{n - 1} in order")
    manifest = json.loads((out / "manifest.json").read_text())
    cols = {c: table.column(c).to_numpy(zero_copy_only=False) for c in
            METRICS + ("sink_rate_mps", "lift_factor", "end_time_s")}
    status = np.array(table.column("status").to_pylist())
    if not (np.array_equal(cols["sink_rate_mps"], sink) and np.array_equal(cols["lift_factor"], lift)):
        die(f"touchdown --device {device}: the inputs in cases.parquet are not the cases drawn")
    return dict(wall_s=wall, command=" ".join(cmd), manifest_wall_s=manifest.get("wall_time_s"),
                adapter=manifest.get("adapter"), precision=manifest.get("precision"),
                recomputed_on_cpu=manifest.get("cases_recomputed_on_cpu"), status=status, **cols)


def reference(touchdown: str, gear: Path, sink: np.ndarray, lift: np.ndarray, rtol: float) -> dict:
    """`touchdown case --rtol RTOL --json` for each case: the converged reference."""
    rows = []
    for s, l in zip(sink, lift):
        cmd = [touchdown, "case", str(gear), "--json", "--rtol", repr(rtol),
               "--set", f"sink_rate_mps={float(s)!r}", "--set", f"lift_factor={float(l)!r}"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            die(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stderr.strip()}")
        rows.append(json.loads(r.stdout))
    ref = {m: np.array([row[m] for row in rows], dtype=float) for m in METRICS}
    ref["status"] = np.array([row["status"] for row in rows])
    ref["end_time_s"] = np.array([row["end_time_s"] for row in rows], dtype=float)
    return ref


def rel_errors(values: dict, ref: dict, m: int) -> dict:
    out = {}
    for k in METRICS:
        e = np.abs(np.asarray(values[k][:m], dtype=float) - ref[k]) / np.abs(ref[k])
        out[k] = (float(np.max(e)), float(np.percentile(e, 99)))
    return out


# ---------------------------------------------------------------------------------------------

def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=20000, help="number of cases N (default 20000)")
    ap.add_argument("--touchdown", default=str(REPO / "target" / "release" / "touchdown"),
                    help="the touchdown binary (default target/release/touchdown)")
    ap.add_argument("--gear", default=str(REPO / "campaigns" / "gears" / "naca1154-regime1.toml"))
    ap.add_argument("--seed", type=int, default=20260101, help="seed of the cases (numpy PCG64)")
    ap.add_argument("--chunk", type=int, default=500, help="cases per vmapped JAX call (default 500)")
    ap.add_argument("--jax-workers", type=int, default=os.cpu_count(),
                    help="JAX processes, each compiling once and taking a contiguous share of the cases "
                         "(default: one per core, as touchdown uses every core)")
    ap.add_argument("--jax-max-steps", type=int, default=4096, help="diffrax max_steps per segment")
    ap.add_argument("--ref-cases", type=int, default=200, help="cases of the accuracy check (first M)")
    ap.add_argument("--ref-rtol", type=float, default=1e-10, help="tolerance of the converged reference")
    ap.add_argument("--devices", default="auto", help="touchdown devices: cpu, gpu, cpu,gpu, or auto (cpu, and gpu if an adapter is listed)")
    ap.add_argument("--max-rel-error", type=float, default=1e-2,
                    help="fail if an engine's peak differs from the reference by more (the models disagree)")
    ap.add_argument("--workdir", help="folder for the cases, campaign and outputs (default: a temporary one, removed)")
    ap.add_argument("--json-out", help="write every figure to this JSON file")
    a = ap.parse_args()
    if a.cases < 1 or a.chunk < 1 or a.jax_workers < 1:
        die("--cases, --chunk and --jax-workers must be at least 1", 2)
    touchdown = shutil.which(a.touchdown) or a.touchdown
    if not os.access(touchdown, os.X_OK):
        die(f"no touchdown binary at {a.touchdown}: build it (cargo build --release) or give --touchdown", 2)
    gear = Path(a.gear).resolve()
    try:
        gp = read_gear(gear)
    except Refused as e:
        die(f"{gear}: {e}", 2)

    load_before = os.getloadavg()
    rng = np.random.Generator(np.random.PCG64(a.seed))
    lift = rng.uniform(0.67, 1.0, a.cases)
    sink = rng.uniform(1.0, 4.5, a.cases)
    work = Path(a.workdir).resolve() if a.workdir else Path(tempfile.mkdtemp(prefix="peer_jax_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        return compare(a, touchdown, gear, gp, sink, lift, load_before, work)
    finally:
        if not a.workdir:
            shutil.rmtree(work, ignore_errors=True)


def compare(a, touchdown, gear, gp, sink, lift, load_before, work) -> int:
    """Everything after the arguments: the cases, both engines, the reference, the figures."""
    with open(work / "cases.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case_id", "sink_rate_mps", "lift_factor"])
        for i, (s, l) in enumerate(zip(sink, lift)):
            w.writerow([i, repr(float(s)), repr(float(l))])
    campaign = work / "peer.toml"
    campaign.write_text(
        f'name = "peer-jax"\ndescription = "peer benchmark: regime-1 tire, lift 0.67-1.0, sink 1-4.5 m/s"\n'
        f'gear = {json.dumps(str(gear))}\ncases_file = "cases.csv"\n')

    devices = ["cpu", "gpu"] if a.devices == "auto" else a.devices.split(",")
    if a.devices == "auto" and not has_adapter(touchdown):
        devices = ["cpu"]
    v = subprocess.run([touchdown, "--version"], capture_output=True, text=True)
    if v.returncode != 0 or not v.stdout.startswith("touchdown"):
        die(f"{touchdown} --version did not name touchdown (exit {v.returncode})", 2)
    version = v.stdout.strip()
    print(f"{version}; gear {gear.name}; {a.cases} cases (seed {a.seed}); rtol {RTOL}")
    print(f"machine: {os.cpu_count()} cores, {cpu_model()}; "
          f"load average before: {load_before[0]:.2f} {load_before[1]:.2f} {load_before[2]:.2f}")

    td = {}
    for dev in devices:
        td[dev] = run_touchdown(touchdown, campaign, work / f"out-{dev}", dev, sink, lift)
        r = td[dev]
        print(f"touchdown --device {dev}: {r['wall_s']:.2f} s end to end, {a.cases / r['wall_s']:,.0f} cases/s "
              f"(manifest wall {r['manifest_wall_s']} s; {r['adapter']}, {r['precision']}; "
              f"{r['recomputed_on_cpu']} cases recomputed on the CPU)")

    j = run_jax(gp, a, sink, lift)
    peer, run_s = j["res"], j["run_s"]
    if peer["failed"].any():
        bad = np.flatnonzero(peer["failed"])
        codes = sorted(set(int(c) for c in peer["code"][bad]))
        die(f"JAX failed on {len(bad)} cases, first: case {bad[0]} (sink {float(sink[bad[0]])!r}, "
            f"lift {float(lift[bad[0]])!r}); diffrax result codes {codes} (1: max_steps reached, raise "
            f"--jax-max-steps; 0: more than {MAX_SEGMENTS} segments)")
    if len(peer["peaks"]) != a.cases:
        die(f"JAX returned {len(peer['peaks'])} cases, the cases file has {a.cases}")
    jax_vals = {k: peer["peaks"][:, j] for j, k in enumerate(METRICS)}
    steady = a.cases / run_s
    total = a.cases / j["total_s"]
    print(f"JAX {j['jax']} + diffrax {j['diffrax']} (CPU, float64, {a.jax_workers} process(es), chunks of "
          f"{a.chunk}): compile {j['compile_s']:.2f} s (all workers ready after {j['ready_s']:.2f} s); "
          f"run {run_s:.2f} s, {steady:,.0f} cases/s steady; {total:,.0f} cases/s with the start and "
          f"compile; {j['cpu_s'] / run_s:.2f} cores busy; {peer['steps'].mean():.1f} steps and "
          f"{peer['segments'].mean():.2f} segments per case")

    load_after = os.getloadavg()
    # Accuracy against the converged reference.
    m = min(a.ref_cases, a.cases)
    ref = reference(touchdown, gear, sink[:m], lift[:m], a.ref_rtol)
    engines = {f"touchdown {dev}": td[dev] for dev in devices}
    engines["JAX + diffrax"] = jax_vals
    for name, vals in engines.items():
        for k in METRICS:
            bad = np.flatnonzero(~np.isfinite(np.asarray(vals[k][:m], dtype=float)))
            if len(bad):
                die(f"{name} has no {k} for {len(bad)} of the first {m} cases (case {bad[0]} first)")
    acc = {name: rel_errors(vals, ref, m) for name, vals in engines.items()}
    print(f"\naccuracy on the first {m} cases against touchdown case --rtol {a.ref_rtol:g} "
          f"(relative error: max / 99th percentile)")
    print(f"{'metric':22s}" + "".join(f"{name:>30s}" for name in acc))
    for k in METRICS:
        print(f"{k:22s}" + "".join(f"{acc[name][k][0]:>15.2e}{acc[name][k][1]:>15.2e}" for name in acc))
    ends = {"JAX + diffrax": peer["end_time"][:m]}
    ends.update({f"touchdown {dev}": td[dev]["end_time_s"][:m] for dev in devices})
    for name, e in ends.items():
        same = np.sum(np.abs(e - ref["end_time_s"]) <= 1e-3 * np.maximum(ref["end_time_s"], 1e-3))
        print(f"end time within 0.1 % of the reference's: {name} {same}/{m}")

    for dev in devices:
        names, counts = np.unique(td[dev]["status"], return_counts=True)
        print(f"statuses, touchdown {dev}: " + ", ".join(f"{k} {v}" for k, v in zip(names, counts)))
    print(f"statuses, JAX + diffrax: bottomed_out {int(peer['bottomed'].sum())}, "
          f"the others {int((~peer['bottomed']).sum())}")

    print("\nend to end (cases/s)")
    rows = [(f"touchdown --device {dev}", a.cases / td[dev]["wall_s"]) for dev in devices]
    rows += [("JAX + diffrax, steady state", steady), ("JAX + diffrax, with start and compile", total)]
    for name, rate in rows:
        print(f"  {name:34s} {rate:>12,.0f}")
    ratios = {}
    for dev in devices:
        rate = a.cases / td[dev]["wall_s"]
        ratios[dev] = (rate / steady, rate / total)
        print(f"touchdown --device {dev} / JAX: {rate / steady:.1f} x (JAX steady state), "
              f"{rate / total:.1f} x (JAX with its start and compile)")
    print(f"load average after: {load_after[0]:.2f} {load_after[1]:.2f} {load_after[2]:.2f}")

    worst = max(acc[name][k][0] for name in acc for k in METRICS)
    if a.json_out:
        Path(a.json_out).write_text(json.dumps(dict(
            touchdown_version=version, gear=gear.name, machine=f"{os.cpu_count()} cores, {cpu_model()}", cases=a.cases, seed=a.seed, rtol=RTOL,
            load_before=load_before, load_after=load_after,
            touchdown={dev: dict(wall_s=td[dev]["wall_s"], cases_per_s=a.cases / td[dev]["wall_s"],
                                 adapter=td[dev]["adapter"], precision=td[dev]["precision"],
                                 command=td[dev]["command"]) for dev in devices},
            jax=dict(version=j["jax"], diffrax=j["diffrax"], workers=a.jax_workers, chunk=a.chunk,
                     compile_s=j["compile_s"], ready_s=j["ready_s"], run_s=run_s, total_s=j["total_s"],
                     steady_cases_per_s=steady, total_cases_per_s=total, cores_busy=j["cpu_s"] / run_s,
                     steps_per_case=float(peer["steps"].mean())),
            ratio_vs_jax_steady={d: r[0] for d, r in ratios.items()},
            ratio_vs_jax_total={d: r[1] for d, r in ratios.items()},
            accuracy=dict(cases=m, reference_rtol=a.ref_rtol, errors=acc)), indent=2))
    if worst > a.max_rel_error:
        die(f"an engine's peak differs from the reference by {worst:.2e} (> --max-rel-error "
            f"{a.max_rel_error:g}): the engines do not solve the same model")
    return 0


if __name__ == "__main__":
    sys.exit(main())

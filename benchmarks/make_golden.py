"""Write the golden thesis trajectories of ``tests/golden/`` (mpmath, >= 30 digits).

Usage::

    python benchmarks/make_golden.py --out tests/golden [--dps 40]

Each case is chained segment by segment in mpmath, independently of the
float64 solvers' event location and switch decisions:

* every segment is the mpmath closed form
  (:class:`rollslip_analytic.check.highprec.HPSegment`) started from the
  *mpmath* end state of the previous segment;
* its exit event is located in mpmath from that mpmath state by a scan of the
  exit function ``f`` (rolling: ``+-P_r - mu_s m g``; slip ``s``: ``-s vc``)
  and of its first two time derivatives on a grid of ``GRID_PER_PERIOD`` points
  per shortest period ``T_c`` (below).  A step is searched for a crossing when
  ``f`` changes sign in it, or when ``f'`` falls through 0 (a maximum of ``f``:
  the maximum is located and ``f`` evaluated there, so an overshoot however
  thin is found), or when ``f''`` changes sign while ``f'`` keeps its sign (the
  step is split at the zero of ``f''`` and both halves are searched).  A
  crossing can be missed only if ``f''`` changes sign twice within one step,
  i.e. oscillates ~``GRID_PER_PERIOD/2`` times faster than any time scale of the
  model.  Roots are refined by a bracketing (Illinois) iteration in mpmath to
  ``10^-(dps-5)`` relative;
* the switching decision at each event uses the package's rulebook
  (:func:`rollslip_analytic.model.switching.next_regime`), evaluated on the
  mpmath state rounded to float64 only for that decision (the decision margin
  ``|P_r|/(mu_s m g) - 1`` is recorded: far outside the tie band, so rounding
  cannot change it);
* every switch happens at ``vc = 0``: the next segment starts with
  ``theta' = x'/R`` (in mpmath), as both float64 solvers do.

The float64 exact solver is run afterwards only to *report* how far it is from
the chain (printed; nothing of it is stored).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import sys
import time

import mpmath

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from rollslip_analytic import __version__  # noqa: E402
from rollslip_analytic.check.highprec import DEFAULT_DPS, HPSegment, time_scale  # noqa: E402
from rollslip_analytic.model.params import DiskParams  # noqa: E402
from rollslip_analytic.model.regimes import Regime  # noqa: E402
from rollslip_analytic.model.switching import EndReason, initial_regime, next_regime  # noqa: E402
from rollslip_analytic.studies.provenance import git_commit, modified_files  # noqa: E402

mpf = mpmath.mpf

#: Scan grid: points per shortest period ``T_c = 2 pi / max(omega, sqrt(k/m_eff))``.
GRID_PER_PERIOD = 128

#: The cases: (file stem, thesis overrides, horizon in forcing periods, kind).
CASES = (
    ("thesis_periodic_mu0.004", dict(omega=0.815, mu_s=0.004), 33, "chain"),
    ("thesis_irregular_mu0.01", dict(omega=0.815, mu_s=0.01), 340, "chain"),
    ("thesis_rolling_omega0.83", dict(omega=0.83, mu_s=0.01), 1400, "samples"),
)
N_SAMPLES = 20


class GoldenError(RuntimeError):
    """The golden chain met a situation it does not handle (it never guesses)."""


# ------------------------------------------------------------------ exit function and derivatives
class _Exit:
    """``f, f', f''`` of one exit function of an :class:`HPSegment` (mpmath)."""

    def __init__(self, hp: HPSegment, side: int):
        self.hp, self.side = hp, side
        p = hp.params
        co = hp.co
        self.co = co
        with mpmath.workdps(hp.work_dps):
            m, R, I, g = mpf(p.m), mpf(p.R), mpf(p.I), mpf(p.g)
            self.omg = I / (I + m * R * R)
            self.lim = mpf(p.mu_s) * m * g
            self.F, self.c, self.k = mpf(p.F), mpf(p.c), mpf(p.k)
            self.R = R

    def __call__(self, t):
        """``(f, f', f'')`` at time ``t`` (mpf)."""
        hp, co, s = self.hp, self.co, self.side
        with mpmath.workdps(hp.work_dps):
            y, yd = hp._y(t - hp.t0)
            wt = co.w * t
            sn, cs = mpmath.sin(wt), mpmath.cos(wt)
            ydd = -co.p * yd - co.q * y + co.A * sn + co.C
            yddd = -co.p * ydd - co.q * yd + co.A * co.w * cs
            if hp.regime is Regime.ROLL:
                # P_r = (1 - gamma)(F sin(w t) - c x' - k (x - L)) and its rates
                P = self.omg * (self.F * sn - self.c * yd - self.k * y)
                P1 = self.omg * (self.F * co.w * cs - self.c * ydd - self.k * yd)
                P2 = self.omg * (-self.F * co.w ** 2 * sn - self.c * yddd - self.k * ydd)
                return s * P - self.lim, s * P1, s * P2
            # slip: f = -s vc, vc = x' - R theta', theta'' constant
            a = co.theta_acc
            vc = yd - self.R * (hp.thd0 + a * (t - hp.t0))
            return -s * vc, -s * (ydd - self.R * a), -s * yddd


def _illinois(g, a, b, ga, gb, tol):
    """Root of ``g`` in the bracket ``[a, b]`` (``ga``, ``gb`` of opposite signs
    or ``gb == 0``) by the Illinois variant of regula falsi, to a bracket width
    of ``tol`` relative.  Returns the bracket end where ``g >= 0``."""
    for _ in range(400):
        if gb == 0:
            return b
        if ga == 0:
            return a
        c = b - gb * (b - a) / (gb - ga)
        if not (min(a, b) < c < max(a, b)):
            c = (a + b) / 2
        gc = g(c)
        if (gc < 0) == (gb < 0):
            ga /= 2                 # a is kept: Illinois halves its weight
        else:
            a, ga = b, gb
        b, gb = c, gc
        if abs(b - a) <= tol * max(abs(b), 1):
            return b if gb >= 0 else a
    raise GoldenError(f"root refinement did not converge in [{a}, {b}]")


def _first_crossing(ex: _Exit, a, b, fa, fb, tol):
    """First upward crossing of ``f`` in the step ``[a, b]`` (``fa = ex(a)``,
    ``fb = ex(b)``, ``fa[0] < 0``), or ``None``."""
    f = lambda t: ex(t)[0]
    if fb[0] >= 0:
        return _illinois(f, a, b, fa[0], fb[0], tol)
    d1a, d1b = fa[1], fb[1]
    if d1a > 0 and d1b <= 0:
        # a maximum of f inside the step: locate it and look at its value
        tm = _illinois(lambda t: -ex(t)[1], a, b, -d1a, -d1b, tol)
        fm = ex(tm)
        if fm[0] >= 0:
            return _illinois(f, a, tm, fa[0], fm[0], tol)
        return None
    if (d1a > 0) == (d1b > 0) and (fa[2] > 0) != (fb[2] > 0):
        # f' keeps its sign at the ends but f'' changes sign: f' may have two
        # zeros inside; split at the zero of f'' and search both halves
        tc = _illinois(lambda t: ex(t)[2], a, b, fa[2], fb[2], tol)
        fc = ex(tc)
        if fc[0] >= 0:
            return _illinois(f, a, tc, fa[0], fc[0], tol)
        for lo, hi, flo, fhi in ((a, tc, fa, fc), (tc, b, fc, fb)):
            if flo[1] > 0 and fhi[1] <= 0:
                r = _first_crossing(ex, lo, hi, flo, fhi, tol)
                if r is not None:
                    return r
    return None


def _scan(hp: HPSegment, t_max, h, sides, tol, peak):
    """First exit time of ``hp`` in ``(t_start, t_max]`` over the exit functions
    ``sides`` (a list of :class:`_Exit`), or ``None``.  ``peak`` (a one-element
    list) receives the largest grid value of ``f`` (how close the segment came
    to an exit)."""
    t = hp.t0
    prev = [ex(t) for ex in sides]
    peak[0] = max(fv[0] for fv in prev)
    for ex, fv in zip(sides, prev):
        if hp.regime is Regime.ROLL:
            if fv[0] >= 0:
                raise GoldenError(f"rolling segment at t={t} starts outside the friction cone")
        elif not (fv[1] < 0):
            raise GoldenError(f"slip segment at t={t} does not start moving inward (f'={fv[1]})")
    first = True
    while t < t_max:
        tn = min(t + h, t_max)
        cur = [ex(tn) for ex in sides]
        peak[0] = max([peak[0]] + [fv[0] for fv in cur])
        hits = []
        for ex, fa, fb in zip(sides, prev, cur):
            if first and hp.regime is not Regime.ROLL:
                # f = 0 at the start of a slip (vc = 0) and falls: only a crossing
                # back up inside the first step would be an event
                if fb[0] >= 0 or fb[1] > 0:
                    raise GoldenError(f"slip starting at t={hp.t0} turns back within one grid step")
                continue
            r = _first_crossing(ex, t, tn, fa, fb, tol)
            if r is not None:
                hits.append(r)
        if hits:
            return min(hits)
        t, prev, first = tn, cur, False
    return None


# ------------------------------------------------------------------ the chain
def chain(params: DiskParams, t_end: float, dps: int, log=print):
    """Segments of the run from rest at ``t = 0`` to ``t_end`` in mpmath."""
    Tc = time_scale(params)
    h = mpf(Tc) / GRID_PER_PERIOD
    tol = mpf(10) ** (-(dps - 5))
    y0 = (params.L, 0.0, 0.0, 0.0)
    regime = initial_regime(params, 0.0, y0)
    t = mpf(0)
    y = [mpf(v) for v in y0]
    segs = []
    with mpmath.workdps(dps + 10):
        T = mpf(t_end)
        while True:
            hp = HPSegment(params, regime, t, y, dps)
            sides = ([_Exit(hp, 1), _Exit(hp, -1)] if regime is Regime.ROLL
                     else [_Exit(hp, regime.sign)])
            peak = [None]
            te = _scan(hp, T, h, sides, tol, peak)
            rec = {"index": len(segs), "regime": regime.value, "t_start": t}
            if te is None:
                rec.update(t_end=T, end_reason=EndReason.T_END.value, y_end=list(hp.state(T)))
                if regime is Regime.ROLL:
                    # largest |P_r| / (mu_s m g) on the scan grid: the margin to a slip onset
                    rec["max_force_ratio"] = float((peak[0] + sides[0].lim) / sides[0].lim)
                segs.append(rec)
                break
            ye = list(hp.state(te))
            # conditioning of the event: |f'| T_c / (size of f's terms) at the root
            fv = [ex(te) for ex in sides]
            f0, f1, _ = max(fv, key=lambda v: v[0])
            if regime is Regime.ROLL:
                scale = sides[0].lim
            else:
                scale = abs(ye[1]) + abs(sides[0].R * ye[3])
            new, reason = next_regime(params, regime, float(te), tuple(float(v) for v in ye))
            if reason is None:
                raise GoldenError(f"tie continuing the slip at t={te}: not a golden case")
            ex0 = sides[0]
            P = ex0.omg * (ex0.F * mpmath.sin(hp.co.w * te) - ex0.c * ye[1]
                           - ex0.k * (ye[0] - mpf(params.L)))
            rec.update(t_end=te, end_reason=reason.value, y_end=ye,
                       event_slope=float(abs(f1) * mpf(Tc) / scale),
                       force_ratio=float(abs(P) / ex0.lim))
            segs.append(rec)
            log(f"  {rec['index']:3d} {regime.value:5s} -> {new.value:5s} at t={mpmath.nstr(te, 20)}"
                f" ({reason.value}, slope {rec['event_slope']:.3g}, |P_r|/lim {rec['force_ratio']:.12f})")
            t, y = te, ye
            y[3] = y[1] / mpf(params.R)     # every switch at vc = 0
            regime = new
    return segs


def _fmt_segment(rec, dps):
    out = {"index": rec["index"], "regime": rec["regime"], "t_start": mpmath.nstr(rec["t_start"], dps),
           "t_end": mpmath.nstr(rec["t_end"], dps), "end_reason": rec["end_reason"],
           "y_end": [mpmath.nstr(v, dps) for v in rec["y_end"]]}
    if "max_force_ratio" in rec:
        out["max_force_ratio"] = repr(rec["max_force_ratio"])
    if "event_slope" in rec:
        out["event_slope"] = float(f"{rec['event_slope']:.6g}")
        out["force_ratio"] = repr(rec["force_ratio"])
    return out


def _rolling_samples(params, t_end, dps):
    """The state at N_SAMPLES evenly spaced float64 times of the rolling run (mpmath)."""
    hp = HPSegment(params, Regime.ROLL, 0.0, (params.L, 0.0, 0.0, 0.0), dps)
    out = []
    for i in range(N_SAMPLES):
        ts = t_end * i / (N_SAMPLES - 1)       # a float64 time, stored repr-exact
        out.append({"t": repr(ts), "y": [mpmath.nstr(v, dps) for v in hp.state(ts)]})
    return out


def _package_modified():
    """Whether the package differs from its commit (``None`` outside a checkout)."""
    m = modified_files(("rollslip_analytic",))
    return None if m is None else bool(m)


def _float64_report(params, t_end, segs):
    """Print the float64 exact solver's distance from the chain (not stored)."""
    from rollslip_analytic import solve
    sol = solve(params, t_end)
    n = min(len(sol.segments), len(segs))
    worst = 0.0
    for s, g in zip(sol.segments[:n], segs[:n]):
        if s.regime.value != g["regime"] or s.end_reason.value != g["end_reason"]:
            print(f"  float64 solve differs at segment {g['index']}")
            break
        worst = max(worst, float(abs(mpf(s.t_end) - g["t_end"])))
    print(f"  float64 solve: {len(sol.segments)} segments (golden {len(segs)}), "
          f"worst |dt_switch| {worst:.3g} s over the common prefix")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "tests", "golden"))
    ap.add_argument("--dps", type=int, default=DEFAULT_DPS)
    ap.add_argument("--only", default=None, help="write only the case with this file stem")
    args = ap.parse_args(argv)
    if args.dps < 30:
        ap.error(f"--dps must be >= 30, got {args.dps}")
    os.makedirs(args.out, exist_ok=True)
    for stem, over, periods, kind in CASES:
        if args.only and stem != args.only:
            continue
        params = DiskParams.thesis(**over)
        t_end = periods * params.period
        print(f"{stem}: t_end = {periods} periods = {t_end!r} s, dps {args.dps}")
        wall = time.perf_counter()
        segs = chain(params, t_end, args.dps)
        doc = {
            "case": stem,
            "description": (f"DiskParams.thesis({', '.join(f'{k}={v!r}' for k, v in over.items())}) "
                            f"from rest (x=L, theta=0, at t0=0), {periods} forcing periods"),
            "provenance": {
                "package_version": __version__,
                "git_commit": git_commit(),
                "package_modified_since_commit": _package_modified(),
                "command": f"python benchmarks/make_golden.py --out {args.out} --dps {args.dps}",
                "dps": args.dps,
                "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                "python": platform.python_version(),
                "mpmath": mpmath.__version__,
                "method": ("mpmath closed forms (check.highprec.HPSegment) chained from mpmath end "
                           "states; events located in mpmath by a scan of f, f', f'' on "
                           f"{GRID_PER_PERIOD} points per T_c with bracketed refinement to "
                           f"1e-{args.dps - 5} relative; switch decisions by "
                           "model.switching.next_regime on the mpmath state rounded to float64"),
            },
            "params": {k: repr(v) for k, v in params.to_dict().items()},
            "t0": repr(0.0),
            "t_end": repr(t_end),
            "y0": [repr(v) for v in (params.L, 0.0, 0.0, 0.0)],
            "time_scale": repr(time_scale(params)),
            "n_segments": len(segs),
            "segments": [_fmt_segment(r, args.dps) for r in segs],
        }
        if kind == "samples":
            if len(segs) != 1:
                raise GoldenError(f"{stem}: the sampled case must roll throughout, got {len(segs)} segments")
            doc["samples"] = _rolling_samples(params, t_end, args.dps)
        wall = time.perf_counter() - wall
        doc["provenance"]["generation_seconds"] = round(wall, 1)
        path = os.path.join(args.out, stem + ".json")
        with open(path, "w") as fh:
            json.dump(doc, fh, indent=1)
            fh.write("\n")
        print(f"  wrote {path} ({os.path.getsize(path)} bytes) in {wall:.1f} s")
        _float64_report(params, t_end, segs)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

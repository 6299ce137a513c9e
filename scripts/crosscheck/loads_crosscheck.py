#!/usr/bin/env python3
"""Independent Python (scipy DOP853) reference for the entry loads of the default probe.

The flight: the nominal entry of the default `target` probe (configs/scenarios/
cerberus-network.toml: beta = 10 kg/m^2, L/D = 0, nose radius 0.31 m), from the entry
interface state (t = 0, h = 125 km) to the ground (h = 0). Its loads:

* peak deceleration |a_aero| / g0, g0 = 9.80665 m/s^2 (with L/D = 0, |a_aero| is the drag
  rho V^2 / (2 beta)), with its time and altitude;
* peak dynamic pressure q = rho V^2 / 2, with its time;
* peak Sutton-Graves stagnation-point heat rate qdot = k sqrt(rho / r_n) V^3,
  k = 1.9027e-4 kg^0.5/m (SI), r_n = 0.31 m, with its time;
* heat load Q = integral of qdot dt from entry to the ground.

V is the atmosphere-relative speed |v - omega x r| (atmosphere co-rotating with Mars).

This script shares no code with the Rust crates. It imports the model and the per-interval
DOP853 scheme of `sweep_crosscheck.py` (Python, same directory): Mars constants (mu, R, J2,
rotation), the density table (configs/atmospheres/marsgram2010-nominal.csv, log-linear in
altitude, 0 above 200 km), the entry state, the right-hand sides (one per table interval)
and their node events. Read that script's docstring for the model.

Numerics
--------
* DOP853, rtol 1e-12, atol 1e-6 m / 1e-9 m/s, one solve_ivp call per density-table interval
  (as the sweep script), with dense output kept for every interval ("piece").
* Inside a piece every load is a smooth function of time (one analytic log-linear density
  law), so peaks are found analytically: the time derivative of each load is computed from
  the state and the right-hand side (d ln q/dt = s hdot + 2 Vdot/V, d ln qdot/dt =
  s hdot / 2 + 3 Vdot/V, s the interval's d ln rho/dh, Vdot = v_rel . (a - omega x v) / V)
  on a grid of 32 sub-intervals per piece; a sign change + -> - is root-found with brentq on
  the dense output (an interior peak), and a derivative positive at the end of one piece and
  negative at the start of the next is a peak on the table node between them (a kink of the
  log-linear table). The largest candidate is the peak. Its state is then re-integrated with
  true steps from the piece start (not dense output), the node time of a node peak refined by
  Newton on h(t) - h_node.
* Heat load: scipy.integrate.quad (adaptive Gauss-Kronrod, epsrel 1e-12) of qdot over every
  piece on its dense output, summed. Second method: the heat load as a 7th state
  (dQ/dt = qdot) integrated with the trajectory by DOP853 (rtol 1e-12).
* Convergence: everything again at rtol 1e-13; the one-sided log-derivatives at each peak
  (how fast a value falls off a peak on a kink: first order in the time error) are stored
  for the tolerance analysis of the Rust test.
* AMAT (Girija et al.), if `loads_amat.json` (written by `loads_amat.py` in its own venv)
  is present, is embedded in the output with its relative differences from this reference.

Run (from the repository root):

    python3 -m venv /tmp/xcheck-venv
    /tmp/xcheck-venv/bin/pip install -r scripts/crosscheck/requirements.txt
    /tmp/xcheck-venv/bin/python scripts/crosscheck/loads_crosscheck.py

Writes scripts/crosscheck/loads_reference.json. About 8 s, single process.
"""

import json
import math
import os
import platform
import sys
import time

import numpy as np
import scipy
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sweep_crosscheck as sw  # noqa: E402  (the model and the per-interval scheme)

OUT_JSON = os.path.join(HERE, "loads_reference.json")
AMAT_JSON = os.path.join(HERE, "loads_amat.json")

G0 = 9.80665                  # m/s^2, standard gravity (deceleration unit)
K_SG = 1.9027e-4              # kg^0.5/m, Sutton-Graves constant for Mars (SI)
NOSE_RADIUS_M = 0.31          # cerberus-network [probe] nose_radius_m
BETA = sw.BETA                # 10 kg/m^2 (cerberus-network [probe] beta_kg_m2)
GRID = 32                     # derivative-sign grid per piece
CM2 = 1e4                     # cm^2 per m^2


# ---------------------------------------------------------------- pieces of the flight
class Piece:
    """One table interval of the flight: solve_ivp solution with dense output."""

    def __init__(self, seg, t0, y0, sol):
        self.seg, self.t0, self.y0, self.sol = seg, t0, np.array(y0), sol
        self.t1 = float(sol.t[-1])
        if seg == sw.VACUUM:
            self.h_lo = self.ln0 = self.slope = None
        else:
            self.h_lo = sw.TAB_H[seg]
            self.ln0 = sw.TAB_LNRHO[seg]
            self.slope = ((sw.TAB_LNRHO[seg + 1] - sw.TAB_LNRHO[seg])
                          / (sw.TAB_H[seg + 1] - sw.TAB_H[seg]))

    def state(self, t, exact=False):
        """Dense output at t, or (exact) a true-step re-integration from the piece start."""
        if not exact or t == self.t0:
            return self.sol.sol(t) if not exact else self.y0.copy()
        sub = solve_ivp(sw.RHS[self.seg], (self.t0, t), self.y0, method=sw.METHOD,
                        rtol=self.rtol, atol=sw.ATOL)
        return sub.y[:, -1]


def fly(rtol):
    """Entry (t = 0) to the ground, one piece per table interval. Returns (pieces, t_impact)."""
    t, s = 0.0, sw.entry_state()
    seg = sw.pick_segment(sw.alt_of(s), sw.hdot_of(s) > 0.0)
    pieces = []
    for _ in range(100000):
        sol = solve_ivp(sw.RHS[seg], (t, sw.DAY), s, method=sw.METHOD, rtol=rtol,
                        atol=sw.ATOL, events=sw.EVENTS[seg], dense_output=True)
        if sol.status != 1:
            raise RuntimeError(f"piece {seg} did not end on a node: {sol.message}")
        p = Piece(seg, t, s, sol)
        p.rtol = rtol
        k = 0 if len(sol.t_events[0]) else 1
        t, s = float(sol.t_events[k][0]), sol.y_events[k][0].copy()
        p.t1 = t
        pieces.append(p)
        if k == 0 and seg == 0:
            return pieces, t
        if k == 0:
            seg = sw.N_INT - 1 if seg == sw.VACUUM else seg - 1
        else:
            seg = sw.VACUUM if seg == sw.N_INT - 1 else seg + 1
    raise RuntimeError("too many pieces")


# ---------------------------------------------------------------- loads at a state
def loads_at(p, y):
    """(h, rho, V, q, decel_g, qdot, dlnq_dt, dlnqdot_dt) at state y in piece p."""
    x, yy, z, vx, vy, vz = (float(c) for c in y)
    r = math.sqrt(x * x + yy * yy + z * z)
    h = r - sw.R_MARS
    if p.slope is None:
        return h, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    rho = math.exp(p.ln0 + p.slope * (h - p.h_lo))
    w = sw.OMEGA
    vr = np.array([vx + w * yy, vy - w * x, vz])           # v - omega x r
    V = float(np.linalg.norm(vr))
    a = np.array(sw.RHS[p.seg](0.0, np.asarray(y, dtype=float))[3:])
    ar = a - w * np.array([-vy, vx, 0.0])                   # d v_rel/dt = a - omega x v
    vdot_over_v = float(vr @ ar) / (V * V)
    hdot = (x * vx + yy * vy + z * vz) / r
    q = 0.5 * rho * V * V
    qdot = K_SG * math.sqrt(rho / NOSE_RADIUS_M) * V ** 3
    return (h, rho, V, q, q / (BETA * G0), qdot,
            p.slope * hdot + 2.0 * vdot_over_v, 0.5 * p.slope * hdot + 3.0 * vdot_over_v)


QUANT = {"q": (3, 6), "qdot": (5, 7)}  # value index, log-derivative index in loads_at


def find_peak(pieces, name):
    """The peak of load `name` ('q' or 'qdot'): (t, piece, kind, one-sided log-derivatives)."""
    iv, idv = QUANT[name]
    cands = []
    for n, p in enumerate(pieces):
        if p.slope is None:
            continue
        ts = np.linspace(p.t0, p.t1, GRID + 1)
        d = [loads_at(p, p.sol.sol(t))[idv] for t in ts]
        for i in range(GRID):
            if d[i] > 0.0 >= d[i + 1]:
                t = brentq(lambda tt: loads_at(p, p.sol.sol(tt))[idv], ts[i], ts[i + 1],
                           xtol=1e-12, rtol=1e-15)
                cands.append((loads_at(p, p.sol.sol(t))[iv], t, n, "interior"))
        nxt = pieces[n + 1] if n + 1 < len(pieces) else None
        if nxt is not None and nxt.slope is not None and d[-1] > 0.0:
            if loads_at(nxt, nxt.sol.sol(nxt.t0))[idv] < 0.0:
                cands.append((loads_at(p, p.sol.sol(p.t1))[iv], p.t1, n, "node"))
    value, t, n, kind = max(cands)
    p = pieces[n]
    if kind == "node":
        # refine the node crossing h(t) = h_lo of piece p on true steps (Newton)
        for _ in range(8):
            y = p.state(t, exact=True)
            dh = sw.alt_of(y) - p.h_lo
            if abs(dh) < 1e-9:
                break
            t -= dh / sw.hdot_of(y)
        nxt = pieces[n + 1]
        left = loads_at(p, p.state(t, exact=True))[idv]
        right = loads_at(nxt, nxt.sol.sol(nxt.t0))[idv]
    else:
        left = right = 0.0
    return t, p, kind, (left, right)


def peak_record(pieces, name):
    t, p, kind, (dl, dr) = find_peak(pieces, name)
    y_exact = p.state(t, exact=True)
    h, rho, V, q, g, qdot, _, _ = loads_at(p, y_exact)
    dense = loads_at(p, p.sol.sol(t))
    iv, idv = QUANT[name]
    # curvature d^2 ln f/dt^2 beside the peak (central difference of the analytic first
    # derivative, inside the piece): the value error of a peak found to +-dt is ~ |c| dt^2 / 2
    dt = 1e-3
    ta, tb = max(t - dt, p.t0), min(t + dt, p.t1)
    curv = (loads_at(p, p.sol.sol(tb))[idv] - loads_at(p, p.sol.sol(ta))[idv]) / (tb - ta)
    return dict(
        time_s=t, altitude_km=h / 1e3, kind=kind, rho_kg_m3=rho, speed_m_s=V,
        dynamic_pressure_pa=q, deceleration_g=g, heat_rate_w_cm2=qdot / CM2,
        node_altitude_km=(p.h_lo / 1e3 if kind == "node" else None),
        dlog_dt_before_per_s=dl, dlog_dt_after_per_s=dr,
        d2log_dt2_per_s2=(curv if kind == "interior" else None),
        hdot_m_s=sw.hdot_of(y_exact),
        dense_vs_reintegrated_rel=abs(dense[iv] / loads_at(p, y_exact)[iv] - 1.0),
    )


def heat_load_quad(pieces):
    total, err = 0.0, 0.0
    for p in pieces:
        if p.slope is None:
            continue
        val, e = quad(lambda t: loads_at(p, p.sol.sol(t))[5], p.t0, p.t1, epsabs=0.0,
                      epsrel=1e-12, limit=200)
        total += val
        err += e
    return total / CM2, err / CM2


def heat_load_between(pieces, t_a, t_b):
    """Integral of qdot over [t_a, t_b] (quad on the dense output), J/cm^2."""
    total = 0.0
    for p in pieces:
        lo, hi = max(p.t0, t_a), min(p.t1, t_b)
        if p.slope is None or hi <= lo:
            continue
        total += quad(lambda t: loads_at(p, p.sol.sol(t))[5], lo, hi, epsabs=0.0,
                      epsrel=1e-12, limit=200)[0]
    return total / CM2


def heat_load_ode(rtol):
    """Second method: Q as a 7th state, same per-interval DOP853 scheme, to the ground."""
    atol7 = np.concatenate([sw.ATOL, [1e-3]])              # J/m^2 (Q ~ 1.6e7 J/m^2)

    def rhs7(seg):
        f = sw.RHS[seg]
        if seg == sw.VACUUM:
            return lambda t, s: list(f(t, s[:6])) + [0.0]
        h0, ln0 = sw.TAB_H[seg], sw.TAB_LNRHO[seg]
        sl = (sw.TAB_LNRHO[seg + 1] - ln0) / (sw.TAB_H[seg + 1] - h0)

        def g(t, s):
            x, y, z, vx, vy, vz = s[:6].tolist()
            rho = math.exp(ln0 + sl * (math.sqrt(x * x + y * y + z * z) - sw.R_MARS - h0))
            wx, wy = vx + sw.OMEGA * y, vy - sw.OMEGA * x
            V = math.sqrt(wx * wx + wy * wy + vz * vz)
            return list(f(t, s[:6])) + [K_SG * math.sqrt(rho / NOSE_RADIUS_M) * V ** 3]
        return g

    def ev7(seg):
        out = []
        for e in sw.EVENTS[seg]:
            def ee(t, s, e=e):
                return e(t, s[:6])
            ee.terminal, ee.direction = True, e.direction
            out.append(ee)
        return out

    t, s = 0.0, np.concatenate([sw.entry_state(), [0.0]])
    seg = sw.pick_segment(sw.alt_of(s), False)
    while True:
        sol = solve_ivp(rhs7(seg), (t, sw.DAY), s, method=sw.METHOD, rtol=rtol, atol=atol7,
                        events=ev7(seg))
        k = 0 if len(sol.t_events[0]) else 1
        t, s = float(sol.t_events[k][0]), sol.y_events[k][0].copy()
        if k == 0 and seg == 0:
            return s[6] / CM2, t
        if k == 0:
            seg = sw.N_INT - 1 if seg == sw.VACUUM else seg - 1
        else:
            seg = sw.VACUUM if seg == sw.N_INT - 1 else seg + 1


def flight_loads(rtol):
    pieces, t_imp = fly(rtol)
    q = peak_record(pieces, "q")
    hr = peak_record(pieces, "qdot")
    hl, hl_err = heat_load_quad(pieces)
    return pieces, dict(
        impact_time_s=t_imp,
        peak_deceleration_g=q["deceleration_g"],
        peak_deceleration_time_s=q["time_s"],
        peak_deceleration_altitude_km=q["altitude_km"],
        peak_dynamic_pressure_pa=q["dynamic_pressure_pa"],
        peak_dynamic_pressure_time_s=q["time_s"],
        peak_heat_rate_w_cm2=hr["heat_rate_w_cm2"],
        peak_heat_rate_time_s=hr["time_s"],
        peak_heat_rate_altitude_km=hr["altitude_km"],
        heat_load_j_cm2=hl,
        heat_load_quad_error_estimate_j_cm2=hl_err,
        peak_dynamic_pressure_detail=q,
        peak_heat_rate_detail=hr,
        n_pieces=len(pieces),
    )


KEYS = ("peak_deceleration_g", "peak_deceleration_time_s", "peak_deceleration_altitude_km",
        "peak_dynamic_pressure_pa", "peak_dynamic_pressure_time_s", "peak_heat_rate_w_cm2",
        "peak_heat_rate_time_s", "heat_load_j_cm2")


def main():
    t_start = time.perf_counter()
    print(f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}")
    pieces, ref = flight_loads(sw.RTOL)
    _, ref13 = flight_loads(1e-13)
    hl_ode, t_imp_ode = heat_load_ode(sw.RTOL)
    hl_ode13, _ = heat_load_ode(1e-13)
    # heat load after t = 403.20 s (AMAT's last 0.01 s grid point above the ground)
    t_grid_last = math.floor(ref["impact_time_s"] / 0.01) * 0.01
    tail = heat_load_between(pieces, t_grid_last, ref["impact_time_s"])

    conv = {k: ref13[k] - ref[k] for k in KEYS}
    out = dict(
        description="Independent Python (scipy DOP853) reference for the entry loads of the "
                    "default target probe (cerberus-network nominal entry, entry interface to "
                    "the ground); see the loads_crosscheck.py docstring. 'amat' (if present): "
                    "the same flight in AMAT, see loads_amat.py.",
        software=dict(python=platform.python_version(), numpy=np.__version__,
                      scipy=scipy.__version__),
        model=dict(mu_m3_s2=sw.MU, radius_m=sw.R_MARS, j2=sw.J2,
                   rotation_period_days=sw.ROT_PERIOD_DAYS, omega_rad_s=sw.OMEGA,
                   beta_kg_m2=BETA, lift_to_drag=0.0, nose_radius_m=NOSE_RADIUS_M,
                   sutton_graves_k_si=K_SG, standard_gravity_m_s2=G0,
                   atmosphere="configs/atmospheres/marsgram2010-nominal.csv, log-linear in "
                              "altitude, 0 above 200 km",
                   speed="atmosphere-relative |v - omega x r| (co-rotating atmosphere)",
                   altitude="spherical, |r| - R", entry=sw.ENTRY,
                   flight="entry interface (t = 0) to the ground (h = 0)"),
        integrator=dict(method=sw.METHOD, rtol=sw.RTOL, atol_pos_m=1e-6, atol_vel_m_s=1e-9,
                        segmentation="one solve_ivp call per density-table interval",
                        peaks="root of the analytic time derivative (brentq on dense output) "
                              "or a table node; state re-integrated on true steps",
                        heat_load="quad (epsrel 1e-12) on each interval's dense output; "
                                  "check: heat load as a 7th ODE state"),
        scipy_dop853=ref,
        scipy_dop853_rtol1e13=ref13,
        convergence_rtol1e13_minus_rtol1e12=conv,
        heat_load_as_ode_state=dict(rtol1e12_j_cm2=hl_ode, rtol1e13_j_cm2=hl_ode13,
                                    impact_time_s=t_imp_ode,
                                    rel_diff_vs_quad=hl_ode / ref["heat_load_j_cm2"] - 1.0),
        heat_load_after_last_0p01s_grid_point_j_cm2=dict(t_from_s=t_grid_last, value=tail),
        max_abs_dlnrho_dh_below_entry_per_m=max(
            abs(sw.TAB_LNRHO[i + 1] - sw.TAB_LNRHO[i]) / (sw.TAB_H[i + 1] - sw.TAB_H[i])
            for i in range(sw.N_INT) if sw.TAB_H[i + 1] <= sw.ENTRY["alt_m"]),
    )
    if os.path.exists(AMAT_JSON):
        with open(AMAT_JSON) as fh:
            amat = json.load(fh)
        out["amat"] = amat
        out["amat_rel_diff_vs_scipy"] = {
            run: {k: (amat[run][k] / ref[k] - 1.0) for k in KEYS
                  if k in amat[run] and not k.endswith("time_s")}
            for run in ("as_shipped", "exact_heading_equation")}
        out["amat_time_diff_vs_scipy_s"] = {
            run: {k: amat[run][k] - ref[k] for k in KEYS if k.endswith("time_s")}
            for run in ("as_shipped", "exact_heading_equation")}
    out["total_runtime_s"] = time.perf_counter() - t_start
    with open(OUT_JSON, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")

    print(f"impact {ref['impact_time_s']:.6f} s; {ref['n_pieces']} pieces")
    for k in KEYS:
        print(f"  {k:32s} {ref[k]:.12g}   (rtol 1e-13: {conv[k]:+.2e})")
    for name, d in (("q", ref["peak_dynamic_pressure_detail"]),
                    ("qdot", ref["peak_heat_rate_detail"])):
        print(f"  peak {name}: {d['kind']} at {d['altitude_km']:.6f} km, one-sided dln/dt "
              f"{d['dlog_dt_before_per_s']:+.3e} / {d['dlog_dt_after_per_s']:+.3e} 1/s, "
              f"curvature {d['d2log_dt2_per_s2']}, hdot {d['hdot_m_s']:.3f} m/s, "
              f"dense vs re-integrated {d['dense_vs_reintegrated_rel']:.1e}")
    print(f"  heat load as ODE state {hl_ode:.12g} J/cm2 (rel {hl_ode / ref['heat_load_j_cm2'] - 1:+.1e})"
          f"; after t = {t_grid_last:.2f} s: {tail:.3e} J/cm2")
    if "amat" in out:
        for run, d in out["amat_rel_diff_vs_scipy"].items():
            print(f"  AMAT {run}: " + ", ".join(f"{k} {v:+.2e}" for k, v in d.items()))
        for run, d in out["amat_time_diff_vs_scipy_s"].items():
            print(f"  AMAT {run} times: " + ", ".join(f"{k} {v:+.2e} s" for k, v in d.items()))
    print(f"wrote {OUT_JSON}; {out['total_runtime_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

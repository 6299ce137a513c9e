#!/usr/bin/env python3
"""Independent cross-check of marsnet's TCM-1 landing-site retargeting ([mc.retarget]).

Question. marsnet `tcm mc` with `mc.retarget={tcm="TCM-1", delta_lon_deg=D}` moves the Phoenix
landing site by D deg of east longitude at TCM-1 (L+10 d) and reports a deterministic TCM-1 /
TCM-2 pair that is nearly symmetric in +-D. This script solves the same problem with its own
model and its own numerics (no code shared with, or algorithm copied from, the Rust crates) to
tell whether the true optimum is symmetric.

Run (no arguments; 12.4 min measured on a shared 2-core machine (8 min unloaded), one core; writes scripts/crosscheck/retarget_reference.json):
    python3 -m venv /tmp/rxc
    /tmp/rxc/bin/pip install -r scripts/crosscheck/retarget_requirements.txt
    /tmp/rxc/bin/python scripts/crosscheck/retarget_crosscheck.py
It needs the release binary target/release/marsnet (outputs under /tmp/retarget_crosscheck):
(1) `tcm design` for the pseudo-injection position (see "Inputs"), (2) after the solution,
the `tcm mc` runs whose numbers are copied into the JSON under "marsnet" for comparison.

Inputs (configs/scenarios/phoenix-{open,close}.toml, read with tomllib)
* [constants]: GM Sun 132712440018, Earth 398600.4418, Mars (system) 42828.37, Jupiter
  (system) 126712764.8 km^3/s^2, Mars radius R = 3397.2 km.  Other GMs (Mercury, Venus, Moon,
  Saturn, Uranus, Neptune): DE421 values (Folkner et al. 2009), constant GM_DE421 below.
* [trajectory] launch_utc, arrival_utc (= TCA of the nominal, arrival_event "tca").
* [aimpoint]: entry radius R + 125 km = 3522.2 km, inertial entry FPA -12.5 deg, entry
  latitude (Open 70 N, Close 65 N) that defines the nominal's B-plane angle.
* [bias]: biased injection aimpoint B.R, B.T and TCA = arrival_utc + delta_tca_h.
* [[tcm]] TCM-1 "L+10d", TCM-2 "L+60d".
* [edl] defaults (commented in the files): beta = 68 kg/m^2, J2 = 1.96045e-3, atmosphere
  configs/atmospheres/marsgram2010-nominal.csv (ln rho interpolated linearly in altitude,
  rho = 0 above the 200 km table top).
* marsnet's pseudo-injection state is not public: its POSITION (first row of the `tcm design`
  trajectory.csv, 1e6 km from the Earth at L+2.14 d (Open)/L+2.23 d (Close)) is the only marsnet
  output used in the solution. The injection VELOCITY is re-solved here (differential
  correction) for the nominal and, separately, for the biased aimpoint; both trajectories
  start at that position, so the biased spacecraft at TCM-1 is on its own biased trajectory
  (Open: 8270 km and 12.2 m/s from the nominal at TCM-1).

Time: UTC -> TT = UTC + 65.184 s (TAI-UTC = 33 s, valid 2006-2008 only, checked); TDB = TT +
1.657 ms sin g. All dynamics in TDB seconds past J2000.

Frames
* ICRF (DE421's frame) throughout: heliocentric before t_sw = nominal TCA - 5 d, Mars-centred
  after it (switch by subtracting DE421's Mars state; the dynamics are the same).
* Mars orientation: IAU 2015 (Archinal et al. 2018) alpha0, delta0, W with all periodic terms;
  body-fixed = Rz(W) Rx(90-delta0) Rz(90+alpha0); planetocentric latitude, east longitude.
  Rotation rate for the atmosphere: 350.891982443297 deg/day about the pole (pole of date at
  the nominal TCA used for J2, the co-rotating atmosphere and the B-plane N axis).
* B-plane (Kizner) of the OSCULATING Mars-centred hyperbola at t_eval = nominal TCA - 8 h
  (a fixed epoch, also for the biased and retargeted trajectories): S = incoming asymptote,
  T = S x N/|S x N| with N the Mars pole, R = S x T; "TCA" = time of periapsis of that
  osculating conic. (bplane_to_state is its exact inverse, checked to 1e-8 km.)

Dynamics ("full model")
* Point masses Sun, Mercury, Venus, Earth, Moon, Mars, Jupiter, Saturn, Uranus, Neptune from
  DE421 (PyPI `de421` + `jplephem`; Earth = EMB - Moon/(1+EMRAT)), cubic-splined at 0.25 d
  (interpolation error < 0.02 km for the Moon, far less for the rest); Mars J2 about the pole in
  the Mars-centred phase. Integrator scipy DOP853, rtol 1e-12, atol 1e-9 (km, km/s).
* Entry interface: event |r| = 3522.2 km. EDL: ballistic, Mars point mass + J2, drag
  -rho |v_rel| v_rel/(2 beta) with v_rel = v - omega x r, landing on |r| = R (spherical altitude);
  DOP853 rtol 1e-9 (landing repeatable to ~1e-7 deg against rtol 1e-12). No EDL stand-in: every
  landing point here, including inside the solvers, is a full ballistic flight.

Problem per scenario and D in {-93, -46.5, 0, +46.5, +93} deg
* Nominal: injection velocity such that the hyperbola at t_eval has TCA = arrival_utc, and the
  trajectory reaches r_E with FPA -12.5 deg at the scenario's entry latitude (of the two B-plane
  angles giving that latitude the one in (-180, -90) deg, the branch marsnet uses). Its [edl]
  landing point is the nominal site (lat0, lon0); the moved site is (lat0, lon0 + D).
* Find dV1 at TCM-1 (spacecraft on the biased trajectory) and dV2 at TCM-2 minimizing
  |dV1| + |dV2| subject to: entry FPA -12.5 deg at r_E, and the [edl] flight lands at the moved
  site. The entry epoch is free.
* Exact reformulation used for speed and robustness: the state at t_eval <-> (B.R, B.T, TCA,
  v_inf vector) of its osculating hyperbola is a bijection, so for the current v_inf the three
  terminal conditions are solved for a site target p = (B.R, B.T, TCA) (Newton on full
  propagations t_eval -> entry -> landing; "solve_site"), and the impulses are constrained by
  "hyperbola at t_eval = p". p is re-solved from the current v_inf at every outer iteration,
  so at convergence the original constraints hold; this is verified by an independent
  end-to-end propagation TCM-1 -> TCM-2 -> entry -> landing without re-seeding (reported
  residuals_end_to_end: FPA and site lat/lon in deg and km).
* Optimizer: sequential convex programming on the 6 components (m/s): constraints linearized
  by forward differences (1e-3 m/s) of full propagations, the convex subproblem
  min |w1|+|w2| s.t. J w = J z - c solved exactly (scipy SLSQP on the analytic subproblem),
  repeated until the step < 2e-4 m/s; then a minimum-norm Newton polish onto the constraints
  (1e-3 km, 1e-3 s). Checks: KKT residual |grad f - J^T lambda| (lambda by least squares) and a
  second start from an infeasible 20 %/80 % split; both reported. (A plain SLSQP on the full
  problem gave the same optimum, 13.5866 m/s at Open +93, but took 10x longer.)
* Also per point: the single impulse at TCM-1 from the biased state (dV2 = 0, Newton), and
  the single impulse at TCM-1 from the NOMINAL state (what marsnet reports as
  results.context.retarget.dv_m_s).

Differences from marsnet's model (known): marsnet integrates Sun, Earth, Mars, Jupiter with
VSOP87A by default; here DE421 and all planets + Moon. marsnet's Close case also has
joint_tcm3 = true and a 500 km radial bias of TCM-2's aimpoint; the JSON therefore also holds
marsnet runs with `--set mc.joint_tcm3=false --set mc.tcm2_radial_bias_km=0` (two-TCM,
like-for-like). This script has no TCM-3 and no radial bias.

Results (rtol 1e-12; TCM-1 + TCM-2, m/s; marsnet = results.tcms deterministic TCM-1 + TCM-2)
  Open   D:     -93     -46.5      0     +46.5     +93    asym(+93 - -93)
    here      13.451   11.463   10.550   11.389   13.587    +0.135
    marsnet   13.391   11.446   10.538   11.368   13.569    +0.178
  Close (two-TCM like-for-like marsnet run: joint_tcm3 = false, radial bias 0)
    here      14.363   10.875    8.708   10.745   14.593    +0.231
    marsnet   13.780   10.677    8.702   10.621   14.333    +0.553
  The optimum is nearly symmetric in +-D because at D = 0 it is almost stationary in the
  arrival time (TCA multiplier 0.027 m/s per hour Open, 0.13 Close, against multipliers of
  +-0.5 to 1.3 m/s per hour at +-46.5 and +-93 deg): the cost grows ~quadratically with the
  required TCA shift and only the odd terms make it asymmetric. Nominal vs marsnet: B-plane
  aimpoint within 1.5 km, entry epoch within 0.25 s, nominal landing within 1.3 km;
  single-impulse retarget from the nominal within 0.004 m/s of marsnet's (where converged).
  Not converged: the Close +93 single impulse from the nominal state (~86 m/s; recorded
  under "failures"; it is not part of the two-impulse answer).

Not done: no STM (all derivatives are finite differences of full propagations); no
integration-tolerance sweep of the whole table (rtol 1e-12 propagation noise shows up as the
~1e-5 m/s floor of the optimizer steps); Mars's pole held at its nominal-TCA value
(it moves ~1e-6 deg over the few days involved).
"""

import datetime as _dt
import json
import math
import os
import subprocess
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize

import de421
from jplephem.ephem import Ephemeris

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
MARSNET = os.path.join(REPO, "target", "release", "marsnet")
OUT_JSON = os.path.join(HERE, "retarget_reference.json")
TMP = "/tmp/retarget_crosscheck"

DEG = math.pi / 180.0
DAY = 86400.0
DELTA_LONS = [-93.0, -46.5, 0.0, 46.5, 93.0]
SCENARIOS = ["phoenix-open", "phoenix-close"]

# Integration tolerances (km, km/s, s).
RTOL = 1e-12
ATOL = 1e-9
EDL_RTOL = 1e-9

# Gravitational parameters of the bodies the scenario files do not give: DE421 values
# (Folkner, Williams & Boggs 2009, Table 8; km^3/s^2), system values for the outer planets.
GM_DE421 = {
    "mercury": 22032.09,
    "venus": 324858.592,
    "moon": 4902.800076,
    "saturn": 37940585.2,
    "uranus": 5794548.6,
    "neptune": 6836527.1,
}
# Mars J2 and the ballistic coefficient / atmosphere are the scenario files' [edl] defaults
# (commented keys in configs/scenarios/phoenix-*.toml): J2 from the NSSDC fact sheet, beta 68.
MARS_J2 = 1.96045e-3
BETA_DEFAULT = 68.0


# ----------------------------------------------------------------------------------------
# Time
# ----------------------------------------------------------------------------------------
def utc_to_tdb_s(utc):
    """'YYYY-MM-DDTHH:MM:SS[.fff] UTC' -> TDB seconds past J2000 (TDB).

    TT - UTC = 32.184 + 33 s (TAI - UTC = 33 s from 2006-01-01 to 2008-12-31, the only span
    used here); TDB - TT by the usual 1.657 ms sin g term."""
    s = utc.replace(" UTC", "").strip()
    t = _dt.datetime.fromisoformat(s)
    if not (_dt.datetime(2006, 1, 1) <= t < _dt.datetime(2009, 1, 1)):
        raise ValueError("leap-second table only covers 2006-2008: %s" % utc)
    tt = (t - _dt.datetime(2000, 1, 1, 12, 0, 0)).total_seconds() + 65.184
    g = (357.53 + 0.98560028 * tt / DAY) * DEG
    return tt + 0.001657 * math.sin(g + 0.01671 * math.sin(g))


def tdb_to_utc_str(t):
    g = (357.53 + 0.98560028 * t / DAY) * DEG
    tt = t - 0.001657 * math.sin(g + 0.01671 * math.sin(g))
    d = _dt.datetime(2000, 1, 1, 12, 0, 0) + _dt.timedelta(seconds=tt - 65.184)
    return d.isoformat(timespec="milliseconds") + " UTC"


# ----------------------------------------------------------------------------------------
# Mars orientation: IAU 2015 (Archinal et al. 2018), with the periodic terms.
# ----------------------------------------------------------------------------------------
def mars_orientation(t):
    """Return (alpha0, delta0, W) in radians at TDB seconds t past J2000."""
    d = t / DAY
    T = d / 36525.0
    a0 = (317.269202 - 0.10927547 * T
          + 0.000068 * math.sin((198.991226 + 19139.4819985 * T) * DEG)
          + 0.000238 * math.sin((226.292679 + 38280.8511281 * T) * DEG)
          + 0.000052 * math.sin((249.663391 + 57420.7251593 * T) * DEG)
          + 0.000009 * math.sin((266.183510 + 76560.6367950 * T) * DEG)
          + 0.419057 * math.sin((79.398797 + 0.5042615 * T) * DEG))
    d0 = (54.432516 - 0.05827105 * T
          + 0.000051 * math.cos((122.433576 + 19139.9407476 * T) * DEG)
          + 0.000141 * math.cos((43.058401 + 38280.8753272 * T) * DEG)
          + 0.000031 * math.cos((57.663379 + 57420.7517205 * T) * DEG)
          + 0.000005 * math.cos((79.476401 + 76560.6495004 * T) * DEG)
          + 1.591274 * math.cos((166.325722 + 0.5042615 * T) * DEG))
    W = (176.049863 + 350.891982443297 * d
         + 0.000145 * math.sin((129.071773 + 19140.0328244 * T) * DEG)
         + 0.000157 * math.sin((36.352167 + 38281.0473591 * T) * DEG)
         + 0.000040 * math.sin((56.668646 + 57420.9295360 * T) * DEG)
         + 0.000001 * math.sin((67.364003 + 76560.2552215 * T) * DEG)
         + 0.000001 * math.sin((104.792680 + 95700.4387578 * T) * DEG)
         + 0.584542 * math.sin((95.391654 + 0.5042615 * T) * DEG))
    return a0 * DEG, d0 * DEG, (W % 360.0) * DEG


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def icrf_to_mars_fixed(t):
    a0, d0, W = mars_orientation(t)
    return rot_z(W) @ rot_x(math.pi / 2 - d0) @ rot_z(math.pi / 2 + a0)


def mars_pole(t):
    a0, d0, _ = mars_orientation(t)
    return np.array([math.cos(d0) * math.cos(a0), math.cos(d0) * math.sin(a0), math.sin(d0)])


MARS_RATE = 350.891982443297 * DEG / DAY  # rad/s, IAU 2015 W rate


# ----------------------------------------------------------------------------------------
# Ephemeris: DE421 from the PyPI package `de421`, heliocentric ICRF, splined for speed.
# ----------------------------------------------------------------------------------------
class Ephem:
    BODIES = ["mercury", "venus", "earth", "moon", "mars", "jupiter", "saturn", "uranus", "neptune"]

    def __init__(self, t0, t1, gm, step_d=0.25):
        self.eph = Ephemeris(de421)
        self.emrat = float(self.eph.EMRAT)
        self.gm = np.array([gm[b] for b in self.BODIES])
        self.gm_sun = gm["sun"]
        n = int(math.ceil((t1 - t0) / (step_d * DAY))) + 1
        ts = t0 + np.arange(n) * step_d * DAY
        pos = np.stack([self.helio_exact(ts, b)[0] for b in self.BODIES], axis=0)  # (nb,3,n)
        self.spline = CubicSpline(ts, pos.reshape(len(self.BODIES) * 3, n).T)
        self.nb = len(self.BODIES)
        self.imars = self.BODIES.index("mars")
        self.t0, self.t1 = ts[0], ts[-1]

    def _raw(self, name, jd):
        p, v = self.eph.position_and_velocity(name, jd)
        return np.asarray(p), np.asarray(v) / DAY

    def helio_exact(self, t, body):
        """Heliocentric position (km) and velocity (km/s) of `body` at TDB seconds t."""
        jd = 2451545.0 + np.asarray(t, dtype=float) / DAY
        sp, sv = self._raw("sun", jd)
        if body in ("earth", "moon"):
            ep, ev = self._raw("earthmoon", jd)
            mp, mv = self._raw("moon", jd)  # geocentric Moon in the JPL export format
            p = ep - mp / (1.0 + self.emrat)
            v = ev - mv / (1.0 + self.emrat)
            if body == "moon":
                p, v = p + mp, v + mv
        else:
            p, v = self._raw(body, jd)
        return p - sp, v - sv

    def bodies(self, t):
        return self.spline(t).reshape(self.nb, 3)


# ----------------------------------------------------------------------------------------
# Dynamics
# ----------------------------------------------------------------------------------------
class Model:
    """n-body (Sun + 8 planets + Moon, DE421) in heliocentric ICRF coordinates before
    t_switch, Mars-centred ICRF coordinates after it (Mars point mass + J2, pole of date
    at the nominal entry, every other body as a third-body perturbation)."""

    def __init__(self, ephem, t_switch, mu_mars, r_mars, pole):
        self.e = ephem
        self.t_sw = t_switch
        self.mu_m = mu_mars
        self.R = r_mars
        self.pole = pole
        self.gm_others = np.concatenate([[ephem.gm_sun], np.delete(ephem.gm, ephem.imars)])
        self.nfev = 0

    def acc_helio(self, t, r):
        b = self.e.bodies(t)
        d = b - r
        dn = np.linalg.norm(d, axis=1)
        bn = np.linalg.norm(b, axis=1)
        gm = self.e.gm
        a = -self.e.gm_sun * r / np.dot(r, r) ** 1.5
        a += (gm[:, None] * (d / dn[:, None] ** 3 - b / bn[:, None] ** 3)).sum(axis=0)
        return a

    def acc_mars(self, t, rho):
        b = self.e.bodies(t)
        bm = b[self.e.imars]
        # other bodies (Sun at the origin of the heliocentric frame) relative to Mars
        others = np.vstack([-bm[None, :], np.delete(b, self.e.imars, axis=0) - bm])
        d = others - rho
        dn = np.linalg.norm(d, axis=1)
        on = np.linalg.norm(others, axis=1)
        r2 = np.dot(rho, rho)
        r = math.sqrt(r2)
        a = -self.mu_m * rho / (r2 * r)
        a += (self.gm_others[:, None] * (d / dn[:, None] ** 3 - others / on[:, None] ** 3)).sum(axis=0)
        z = np.dot(rho, self.pole)
        k = -1.5 * MARS_J2 * self.mu_m * self.R ** 2 / r ** 5
        a += k * ((1.0 - 5.0 * z * z / r2) * rho + 2.0 * z * self.pole)
        return a

    def rhs_h(self, t, y):
        self.nfev += 1
        return np.concatenate([y[3:], self.acc_helio(t, y[:3])])

    def rhs_m(self, t, y):
        self.nfev += 1
        return np.concatenate([y[3:], self.acc_mars(t, y[:3])])

    def to_mars(self, t, x):
        p, v = self.e.helio_exact(t, "mars")
        return np.concatenate([x[:3] - p.reshape(3), x[3:] - v.reshape(3)])

    def propagate(self, t0, x0, t1, entry_stop=False, r_entry=None):
        """x0 is heliocentric if t0 < t_sw, Mars-centred otherwise; returns (t, x, frame)
        with frame 'h' or 'm'. With entry_stop, stops at |rho| = r_entry (Mars phase) and
        returns the event time and state (raises if no entry before t1)."""
        t, x = t0, np.array(x0, dtype=float)
        if t < self.t_sw:
            tend = min(t1, self.t_sw)
            if tend > t:
                sol = solve_ivp(self.rhs_h, (t, tend), x, method="DOP853", rtol=RTOL, atol=ATOL)
                if not sol.success:
                    raise RuntimeError(sol.message)
                x = sol.y[:, -1]
                t = tend
            if t1 <= self.t_sw:
                return t, x, "h"
            x = self.to_mars(t, x)
        if t1 > t:
            events = None
            if entry_stop:
                def ev(tt, y):
                    return np.dot(y[:3], y[:3]) - r_entry ** 2
                ev.terminal = True
                ev.direction = -1
                events = ev
            sol = solve_ivp(self.rhs_m, (t, t1), x, method="DOP853", rtol=RTOL, atol=ATOL, events=events)
            if not sol.success:
                raise RuntimeError(sol.message)
            if entry_stop:
                if len(sol.t_events[0]) == 0:
                    raise NoEntry()
                return sol.t_events[0][0], sol.y_events[0][0], "m"
            x = sol.y[:, -1]
            t = t1
        elif entry_stop:
            raise NoEntry()
        return t, x, "m"


class NoEntry(Exception):
    pass


# ----------------------------------------------------------------------------------------
# Osculating Mars-centred hyperbola <-> B-plane parameters
# ----------------------------------------------------------------------------------------
def bplane_frame(S, N):
    T = np.cross(S, N)
    T /= np.linalg.norm(T)
    R = np.cross(S, T)
    return T, R


def state_to_bplane(t, x, mu, N):
    """Osculating hyperbola of Mars-centred state x at t -> dict with B.R, B.T (km), TCA
    (TDB s, time of periapsis of the osculating conic), v_inf vector (km/s), |B|."""
    r, v = x[:3], x[3:]
    rn = np.linalg.norm(r)
    v2 = np.dot(v, v)
    eps = 0.5 * v2 - mu / rn
    if eps <= 0:
        raise ValueError("not hyperbolic")
    vinf = math.sqrt(2 * eps)
    a = mu / vinf ** 2
    h = np.cross(r, v)
    hn = np.linalg.norm(h)
    evec = ((v2 - mu / rn) * r - np.dot(r, v) * v) / mu
    e = np.linalg.norm(evec)
    p_hat = evec / e
    q_hat = np.cross(h / hn, p_hat)
    S = (p_hat + math.sqrt(e * e - 1) * q_hat) / e
    Bhat = np.cross(S, h / hn)
    b = hn / vinf
    T, R = bplane_frame(S, N)
    coshF = (1 + rn / a) / e
    F = math.acosh(max(coshF, 1.0))
    if np.dot(r, v) < 0:
        F = -F
    M = e * math.sinh(F) - F
    n = math.sqrt(mu / a ** 3)
    tca = t - M / n
    return dict(b_r=float(b * np.dot(Bhat, R)), b_t=float(b * np.dot(Bhat, T)), tca=tca,
                vinf_vec=vinf * S, vinf=vinf, b=b)


def bplane_to_state(t, b_r, b_t, tca, vinf_vec, mu, N):
    vinf = np.linalg.norm(vinf_vec)
    S = vinf_vec / vinf
    T, R = bplane_frame(S, N)
    B = b_r * R + b_t * T
    b = np.linalg.norm(B)
    Bhat = B / b
    hhat = np.cross(Bhat, S)
    a = mu / vinf ** 2
    e = math.sqrt(1 + (b / a) ** 2)
    p_hat = (S + math.sqrt(e * e - 1) * Bhat) / e
    q_hat = np.cross(hhat, p_hat)
    n = math.sqrt(mu / a ** 3)
    M = n * (t - tca)
    F = math.asinh(M / e) if abs(M) < 1 else math.copysign(math.log(2 * abs(M) / e + 1.8), M)
    for _ in range(60):
        f = e * math.sinh(F) - F - M
        dF = f / (e * math.cosh(F) - 1)
        F -= dF
        if abs(dF) < 1e-15 * max(1.0, abs(F)):
            break
    nu = 2 * math.atan(math.sqrt((e + 1) / (e - 1)) * math.tanh(F / 2))
    p = a * (e * e - 1)
    rn = p / (1 + e * math.cos(nu))
    r = rn * (math.cos(nu) * p_hat + math.sin(nu) * q_hat)
    vv = math.sqrt(mu / p) * (-math.sin(nu) * p_hat + (e + math.cos(nu)) * q_hat)
    return np.concatenate([r, vv])


# ----------------------------------------------------------------------------------------
# Entry, descent and landing (ballistic)
# ----------------------------------------------------------------------------------------
class Atmosphere:
    def __init__(self, path):
        alts, dens = [], []
        with open(path) as f:
            for line in f:
                if line.startswith("#") or line.startswith("altitude"):
                    continue
                a, d = line.split(",")[:2]
                alts.append(float(a))
                dens.append(float(d))
        self.h_km = np.array(alts) / 1e3
        self.lnrho = np.log(np.array(dens))

    def rho(self, h_km):
        if h_km > self.h_km[-1]:
            return 0.0
        return math.exp(np.interp(h_km, self.h_km, self.lnrho))


class EDL:
    def __init__(self, mu, R, pole, beta, atm):
        self.mu, self.R, self.pole, self.beta, self.atm = mu, R, pole, beta, atm
        self.omega = MARS_RATE * pole

    def rhs(self, t, y):
        r, v = y[:3], y[3:]
        r2 = np.dot(r, r)
        rn = math.sqrt(r2)
        a = -self.mu * r / (r2 * rn)
        z = np.dot(r, self.pole)
        k = -1.5 * MARS_J2 * self.mu * self.R ** 2 / rn ** 5
        a = a + k * ((1.0 - 5.0 * z * z / r2) * r + 2.0 * z * self.pole)
        vr = v - np.cross(self.omega, r)
        rho = self.atm.rho(rn - self.R)  # kg/m^3
        if rho > 0:
            vrn = np.linalg.norm(vr)
            # (kg/m^3)(km/s)^2 / (kg/m^2) = 1e3 * ... km/s^2 : rho*v^2/beta [1/m * km^2/s^2]
            a = a - 0.5 * rho * 1e3 * vrn * vr / self.beta
        return np.concatenate([v, a])

    def fly(self, t_e, x_e):
        def hit(t, y):
            return np.linalg.norm(y[:3]) - self.R
        hit.terminal = True
        hit.direction = -1
        sol = solve_ivp(self.rhs, (0.0, 7200.0), np.array(x_e), method="DOP853",
                        rtol=EDL_RTOL, atol=1e-9, events=hit)
        if len(sol.t_events[0]) == 0:
            raise NoEntry()
        tf = sol.t_events[0][0]
        rf = sol.y_events[0][0][:3]
        M = icrf_to_mars_fixed(t_e + tf)
        rb = M @ rf
        lat = math.degrees(math.asin(rb[2] / np.linalg.norm(rb)))
        lon = math.degrees(math.atan2(rb[1], rb[0])) % 360.0
        return lat, lon, tf


def entry_conditions(t_e, x_e, pole):
    r, v = x_e[:3], x_e[3:]
    fpa = math.degrees(math.asin(np.dot(r, v) / (np.linalg.norm(r) * np.linalg.norm(v))))
    M = icrf_to_mars_fixed(t_e)
    rb = M @ r
    lat = math.degrees(math.asin(rb[2] / np.linalg.norm(rb)))
    lon = math.degrees(math.atan2(rb[1], rb[0])) % 360.0
    return fpa, lat, lon


def wrap180(x):
    return (x + 180.0) % 360.0 - 180.0


# ----------------------------------------------------------------------------------------
# Scenario
# ----------------------------------------------------------------------------------------
def parse_rel(spec, launch, entry):
    s = spec.strip()
    if s.startswith("L+") and s.endswith("d"):
        return launch + float(s[2:-1]) * DAY
    if s.startswith("E-") and s.endswith("d"):
        return entry - float(s[2:-1]) * DAY
    if s.startswith("E-") and s.endswith("h"):
        return entry - float(s[2:-1]) * 3600.0
    raise ValueError(s)


class Scenario:
    def __init__(self, name, eval_before_h=8.0):
        self.name = name
        path = os.path.join(REPO, "configs", "scenarios", name + ".toml")
        with open(path, "rb") as f:
            self.cfg = cfg = tomllib.load(f)
        c = cfg["constants"]
        self.mu_sun = c["mu_sun_km3_s2"]
        self.mu_earth = c["mu_earth_km3_s2"]
        self.mu_mars = c["mu_mars_km3_s2"]
        self.mu_jup = c["mu_jupiter_km3_s2"]
        self.R = c["mars_radius_km"]
        ap = cfg["aimpoint"]
        self.r_entry = self.R + ap["entry_altitude_km"]
        self.fpa = ap["entry_fpa_deg"]
        self.entry_lat = ap["entry_latitude_deg"]
        tr = cfg["trajectory"]
        assert tr["arrival_event"] == "tca"
        self.t_launch = utc_to_tdb_s(tr["launch_utc"])
        self.tca_nom = utc_to_tdb_s(tr["arrival_utc"])
        b = cfg["bias"]
        self.bias = (b["b_r_km"], b["b_t_km"], self.tca_nom + b["delta_tca_h"] * 3600.0)
        edl = cfg.get("edl", {})
        self.beta = edl.get("ballistic_coefficient_kg_m2", BETA_DEFAULT)
        atm = edl.get("atmosphere", "marsgram2010-nominal")
        self.atm = Atmosphere(os.path.join(REPO, "configs", "atmospheres", atm + ".csv"))
        tcms = {t["name"]: t for t in cfg["tcm"]}
        self.t_tcm1 = parse_rel(tcms["TCM-1"]["time"], self.t_launch, None)
        self.t_tcm2 = parse_rel(tcms["TCM-2"]["time"], self.t_launch, None)
        self.t_eval = self.tca_nom - eval_before_h * 3600.0
        self.t_switch = self.tca_nom - 5 * DAY
        gm = dict(GM_DE421)
        gm.update(sun=self.mu_sun, earth=self.mu_earth, mars=self.mu_mars, jupiter=self.mu_jup)
        self.ephem = Ephem(self.t_launch - DAY, self.tca_nom + 6 * DAY, gm)
        self.pole = mars_pole(self.tca_nom)
        self.model = Model(self.ephem, self.t_switch, self.mu_mars, self.R, self.pole)
        self.edl = EDL(self.mu_mars, self.R, self.pole, self.beta, self.atm)
        self.n_prop = 0

    # --- propagation helpers ---------------------------------------------------------
    def to_eval(self, t0, x0):
        self.n_prop += 1
        t, x, fr = self.model.propagate(t0, x0, self.t_eval)
        assert fr == "m"
        return x

    def bplane_of(self, xm):
        return state_to_bplane(self.t_eval, xm, self.mu_mars, self.pole)

    def terminal(self, xm, fly=True):
        """Mars-centred state at t_eval -> entry (epoch, state, fpa, entry lat/lon) and
        the landing (lat, lon, flight time) of the [edl] vehicle."""
        te, xe, _ = self.model.propagate(self.t_eval, xm, self.t_eval + 3 * DAY,
                                         entry_stop=True, r_entry=self.r_entry)
        fpa, lat, lon = entry_conditions(te, xe, self.pole)
        out = dict(t_entry=te, x_entry=xe, fpa=fpa, entry_lat=lat, entry_lon=lon)
        if fly:
            la, lo, tf = self.edl.fly(te, xe)
            out.update(land_lat=la, land_lon=lo, flight_s=tf)
        return out

    def terminal_from_b(self, b_r, b_t, tca, vinf_vec, fly=True):
        xm = bplane_to_state(self.t_eval, b_r, b_t, tca, vinf_vec, self.mu_mars, self.pole)
        return self.terminal(xm, fly)


# ----------------------------------------------------------------------------------------
# Generic damped Newton with forward-difference Jacobian
# ----------------------------------------------------------------------------------------
def newton(fun, x0, h, tol, maxit=30, max_step=None, label=""):
    """Solve fun(x) = 0 (square or under-determined: minimum-norm steps). fun returns a
    scaled residual vector. Returns (x, residual, iterations)."""
    x = np.array(x0, dtype=float)
    f = np.asarray(fun(x))
    for it in range(maxit):
        if np.max(np.abs(f)) < tol:
            return x, f, it
        J = np.empty((len(f), len(x)))
        for j in range(len(x)):
            xp = x.copy()
            xp[j] += h
            J[:, j] = (np.asarray(fun(xp)) - f) / h
        dx = -np.linalg.lstsq(J, f, rcond=None)[0]
        if max_step is not None:
            n = np.linalg.norm(dx)
            if n > max_step:
                dx *= max_step / n
        lam = 1.0
        for _ in range(12):
            try:
                fn = np.asarray(fun(x + lam * dx))
                if np.linalg.norm(fn) < np.linalg.norm(f) or lam < 1e-3:
                    break
            except (NoEntry, ValueError):
                pass
            lam *= 0.5
        x = x + lam * dx
        f = fn
    if np.max(np.abs(f)) < tol:
        return x, f, maxit
    raise RuntimeError("newton %s did not converge: |f| = %g" % (label, np.max(np.abs(f))))


class Problem:
    """One scenario: the nominal and biased trajectories and the retargeting solutions."""

    B_SCALE = 1.0      # km
    T_SCALE = 1.0      # s

    def __init__(self, sc, inj_t, inj_x):
        self.sc = sc
        self.inj_t = inj_t
        self.inj_x0 = np.array(inj_x)

    # B-plane residual of a Mars-centred state at t_eval against a target (km, km, s)
    def bres(self, xm, target):
        bp = self.sc.bplane_of(xm)
        return np.array([(bp["b_r"] - target[0]) / self.B_SCALE,
                         (bp["b_t"] - target[1]) / self.B_SCALE,
                         (bp["tca"] - target[2]) / self.T_SCALE])

    def target_injection(self, target, v_guess):
        """Injection velocity (pseudo-injection position held) so that the osculating
        hyperbola at t_eval has B.R, B.T, TCA = target."""
        r0 = self.inj_x0[:3]

        def fun(v):
            return self.bres(self.sc.to_eval(self.inj_t, np.concatenate([r0, v])), target)
        v, f, it = newton(fun, v_guess, 1e-7, 1e-4, maxit=40, max_step=2e-3, label="injection")
        return v, it

    # ---- inner solves from the hyperbola at t_eval ---------------------------------------
    def solve_entry_latitude(self, vinf_vec, tca, guess):
        """(B.R, B.T) with entry FPA and entry latitude of the scenario at TCA = tca."""
        sc = self.sc

        def fun(b):
            o = sc.terminal_from_b(b[0], b[1], tca, vinf_vec, fly=False)
            return np.array([o["fpa"] - sc.fpa, o["entry_lat"] - sc.entry_lat]) * 1e3
        b, f, it = newton(fun, guess, 1e-2, 1e-4, maxit=30, max_step=500.0, label="entry-lat")
        return b

    def solve_site(self, vinf_vec, site, guess):
        """(B.R, B.T, TCA) of the hyperbola with this v_inf whose [edl] flight lands on site
        (lat, lon deg) with the scenario entry FPA. Chord Newton: the forward-difference
        Jacobian (steps 0.1 km, 0.1 km, 0.1 s) is kept between calls and refreshed when the
        contraction is poor."""
        sc = self.sc

        def fun(p):
            o = sc.terminal_from_b(p[0], p[1], p[2], vinf_vec, fly=True)
            return np.array([(o["fpa"] - sc.fpa) * 1e3, (o["land_lat"] - site[0]) * 1e3,
                             wrap180(o["land_lon"] - site[1]) * 1e3])

        def jac(p, f):
            J = np.empty((3, 3))
            for j in range(3):
                pp = p.copy()
                pp[j] += 0.1
                J[:, j] = (fun(pp) - f) / 0.1
            return J
        p = np.array(guess, dtype=float)
        f = fun(p)
        J = getattr(self, "_site_J", None)
        fresh = False
        if J is None:
            J, fresh = jac(p, f), True
        for it in range(80):
            if np.max(np.abs(f)) < 1e-3:
                self._site_J = J
                return p, f
            dp = -np.linalg.solve(J, f)
            n = np.linalg.norm(dp)
            if n > 30000.0:
                dp *= 30000.0 / n
            fn = None
            for _ in range(12):
                try:
                    fn = fun(p + dp)
                    break
                except (NoEntry, ValueError):
                    dp *= 0.5
            if fn is None:
                raise RuntimeError("site solve: no entry along the Newton step")
            if np.linalg.norm(fn) > 0.3 * np.linalg.norm(f) and not fresh:
                J, fresh = jac(p, f), True
                continue
            if np.linalg.norm(fn) >= np.linalg.norm(f):  # fresh Jacobian, no decrease: damp
                for _ in range(10):
                    dp *= 0.5
                    try:
                        fn = fun(p + dp)
                    except (NoEntry, ValueError):
                        continue
                    if np.linalg.norm(fn) < np.linalg.norm(f):
                        break
            p, f, fresh = p + dp, fn, False
        raise RuntimeError("site solve did not converge: %s" % f)

    # ---- trajectories ------------------------------------------------------------------
    def build_nominal(self):
        sc = self.sc
        v = self.inj_x0[3:].copy()
        bp = sc.bplane_of(sc.to_eval(self.inj_t, self.inj_x0))
        vi = bp["vinf"]
        vE = math.sqrt(vi * vi + 2 * sc.mu_mars / sc.r_entry)
        B = sc.r_entry * vE * math.cos(sc.fpa * DEG) / vi
        th = -100.0 * DEG  # branch (-180, -90) deg of the two entry-latitude solutions
        b = self.solve_entry_latitude(bp["vinf_vec"], sc.tca_nom, [B * math.sin(th), B * math.cos(th)])
        for k in range(6):
            v, it = self.target_injection((b[0], b[1], sc.tca_nom), v)
            bp = sc.bplane_of(sc.to_eval(self.inj_t, np.concatenate([self.inj_x0[:3], v])))
            b_new = self.solve_entry_latitude(bp["vinf_vec"], sc.tca_nom, b)
            done = np.max(np.abs(b_new - b)) < 1e-3
            b = b_new
            if done:
                break
        v, it = self.target_injection((b[0], b[1], sc.tca_nom), v)
        self.v_inj_nom = v
        self.aim_nom = (b[0], b[1], sc.tca_nom)
        x_inj = np.concatenate([self.inj_x0[:3], v])
        xm = sc.to_eval(self.inj_t, x_inj)
        self.bp_nom = sc.bplane_of(xm)
        self.term_nom = sc.terminal(xm)
        self.site_nom = (self.term_nom["land_lat"], self.term_nom["land_lon"])
        _, self.x1_nom, _ = sc.model.propagate(self.inj_t, x_inj, sc.t_tcm1)
        _, self.x2_nom, _ = sc.model.propagate(self.inj_t, x_inj, sc.t_tcm2)

    def build_biased(self):
        sc = self.sc
        v, it = self.target_injection(sc.bias, self.v_inj_nom)
        self.v_inj_bias = v
        x_inj = np.concatenate([self.inj_x0[:3], v])
        self.bp_bias = sc.bplane_of(sc.to_eval(self.inj_t, x_inj))
        _, self.x1_bias, _ = sc.model.propagate(self.inj_t, x_inj, sc.t_tcm1)
        # closest approach of the biased trajectory in the full model (for information)
        sol = solve_ivp(sc.model.rhs_m, (sc.t_eval, sc.t_eval + 8 * DAY),
                        sc.to_eval(self.inj_t, x_inj), method="DOP853", rtol=RTOL, atol=ATOL,
                        events=lambda t, y: np.dot(y[:3], y[3:]))
        self.bias_true_ca = (float(sol.t_events[0][0]), float(np.linalg.norm(sol.y_events[0][0][:3])))

    # ---- retargeting -------------------------------------------------------------------
    def site_target(self, vinf_vec, site, guess):
        p, f = self.solve_site(vinf_vec, site, guess)
        return p

    def single_impulse(self, x1, site, dv_guess, p_guess):
        """All at TCM-1: dV (km/s) such that the trajectory lands on site. Returns
        (dv, target p, vinf)."""
        sc = self.sc
        dv = np.array(dv_guess, dtype=float)
        p = np.array(p_guess, dtype=float)
        for k in range(8):
            def fun(d):
                return self.bres(sc.to_eval(sc.t_tcm1, x1 + np.concatenate([[0, 0, 0], d])), p)
            dv, f, it = newton(fun, dv, 1e-6, 1e-3, maxit=60, max_step=5e-3, label="single")
            bp = sc.bplane_of(sc.to_eval(sc.t_tcm1, x1 + np.concatenate([[0, 0, 0], dv])))
            p_new = self.site_target(bp["vinf_vec"], site, p)
            done = np.max(np.abs(p_new - p)) < 0.02
            p = p_new
            if done:
                dv, f, it = newton(fun, dv, 1e-6, 1e-3, maxit=60, max_step=5e-3, label="single")
                break
        return dv, p

    def x2_of(self, x1, dv1_ms):
        key = tuple(np.round(dv1_ms, 15))
        c = self._seg1_cache
        if key not in c:
            _, x2, _ = self.sc.model.propagate(self.sc.t_tcm1, x1 + np.concatenate([[0, 0, 0], dv1_ms / 1e3]),
                                               self.sc.t_tcm2)
            if len(c) > 64:
                c.clear()
            c[key] = x2
        return c[key]

    def eval_two(self, x1, z):
        x2 = self.x2_of(x1, z[:3])
        return self.sc.to_eval(self.sc.t_tcm2, x2 + np.concatenate([[0, 0, 0], z[3:] / 1e3]))

    def two_impulse(self, x1, site, z0, p_guess, eps=1e-8, maxit=40):
        """min |dV1| + |dV2| (m/s) subject to: the osculating hyperbola at t_eval equals the
        site target p(v_inf) (B.R, B.T, TCA), p re-solved from the current v_inf at every
        iteration. Sequential convex programming: at z, the constraints are linearized by
        forward differences (1e-3 m/s steps) and the convex sum-of-norms subproblem
        min |w1| + |w2| s.t. J w = J z - c(z) is solved exactly (SLSQP on the analytic
        subproblem); z <- w. A fixed point is a KKT point of the nonlinear problem (checked
        after convergence: grad f = J^T lambda)."""
        sc = self.sc
        self._seg1_cache = {}
        z = np.array(z0, dtype=float)
        p = np.array(p_guess, dtype=float)
        scale = np.array([1e3, 1e3, 3600.0])

        def cons(zz):
            return self.bres(self.eval_two(x1, zz), p) / scale

        def cjac(zz, f0):
            J = np.empty((3, 6))
            for j in range(6):
                zp = zz.copy()
                zp[j] += 1e-3
                J[:, j] = (cons(zp) - f0) / 1e-3
            return J

        def obj(zz):
            return math.sqrt(zz[:3] @ zz[:3] + eps) + math.sqrt(zz[3:] @ zz[3:] + eps)

        def grad(zz):
            return np.concatenate([zz[:3] / math.sqrt(zz[:3] @ zz[:3] + eps),
                                   zz[3:] / math.sqrt(zz[3:] @ zz[3:] + eps)])
        hist = []
        for it in range(maxit):
            c = cons(z)
            J = cjac(z, c)
            rhs = J @ z - c
            sub = minimize(obj, z, jac=grad, method="SLSQP",
                           constraints=[dict(type="eq", fun=lambda w: J @ w - rhs, jac=lambda w: J)],
                           options=dict(maxiter=200, ftol=1e-14))
            step = sub.x - z
            z = sub.x
            bp = sc.bplane_of(self.eval_two(x1, z))
            p = self.site_target(bp["vinf_vec"], site, p)
            cn = cons(z)
            hist.append(dict(iteration=it, cost=float(obj(z)), step_m_s=float(np.linalg.norm(step)),
                             residual_scaled=float(np.max(np.abs(cn)))))
            if np.linalg.norm(step) < 2e-4 and np.max(np.abs(cn)) < 1e-5:
                break
        # final feasibility polish (km, s) and KKT check
        z, f, _ = newton(lambda zz: self.bres(self.eval_two(x1, zz), p), z, 1e-3, 1e-3,
                         maxit=20, label="polish")
        c = cons(z)
        J = cjac(z, c)
        g = grad(z)
        lam, *_ = np.linalg.lstsq(J.T, g, rcond=None)
        kkt = float(np.linalg.norm(g - J.T @ lam))
        return z, p, dict(history=hist, kkt_residual=kkt, multipliers=lam.tolist(),
                          bplane_residual_km_km_s=self.bres(self.eval_two(x1, z), p).tolist())

    def end_to_end(self, x1, dv1_ms, dv2_ms):
        """Direct propagation TCM-1 -> TCM-2 -> entry (no re-seeding at t_eval) + EDL."""
        sc = self.sc
        _, x2, _ = sc.model.propagate(sc.t_tcm1, x1 + np.concatenate([[0, 0, 0], np.asarray(dv1_ms) / 1e3]),
                                      sc.t_tcm2)
        te, xe, _ = sc.model.propagate(sc.t_tcm2, x2 + np.concatenate([[0, 0, 0], np.asarray(dv2_ms) / 1e3]),
                                       sc.t_eval + 3 * DAY, entry_stop=True, r_entry=sc.r_entry)
        fpa, lat, lon = entry_conditions(te, xe, sc.pole)
        la, lo, tf = sc.edl.fly(te, xe)
        return dict(t_entry=te, fpa=fpa, entry_lat=lat, entry_lon=lon, land_lat=la, land_lon=lo,
                    flight_s=tf)


# ----------------------------------------------------------------------------------------
# marsnet runs (only for the injection anchor and for the comparison columns)
# ----------------------------------------------------------------------------------------
def run_marsnet(args, out):
    cmd = [MARSNET] + args + ["--out", out, "--force"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return " ".join(cmd), json.load(f)["results"]


def injection_anchor(name):
    """marsnet's pseudo-injection state (the first row of its trajectory.csv: no TIP state
    is public): position held, velocity only a first guess (quartic fit of the first six
    integrator rows)."""
    out = os.path.join(TMP, "design-" + name)
    cmd, res = run_marsnet(["tcm", "design", "--scenario", name,
                            "--set", "trajectory.bplane_eval_before_entry_h=8"], out)
    d = np.loadtxt(os.path.join(out, "trajectory.csv"), delimiter=",", skiprows=1)
    return cmd, res, d


def marsnet_points(name):
    rows = {}
    variants = {"as_configured": []}
    if name == "phoenix-close":
        variants["two_tcm_like_for_like"] = ["--set", "mc.joint_tcm3=false", "--set", "mc.tcm2_radial_bias_km=0"]
    for vname, extra in variants.items():
        for dl in DELTA_LONS:
            out = os.path.join(TMP, "mc-%s-%s-%g" % (name, vname, dl))
            args = ["tcm", "mc", "--scenario", name, "--set", "trajectory.bplane_eval_before_entry_h=8",
                    "--set", 'mc.retarget={tcm="TCM-1", delta_lon_deg=%g}' % dl, "--samples", "200"] + extra
            try:
                cmd, r = run_marsnet(args, out)
            except subprocess.CalledProcessError:
                args = [a for a in args if not a.startswith("mc.retarget")]
                args = [a for i, a in enumerate(args) if not (a == "--set" and i + 1 < len(args)
                                                             and args[i + 1].startswith("mc.retarget"))]
                cmd, r = run_marsnet(args, out)
            t = {x["name"]: x["dv_m_s"]["deterministic"] for x in r["tcms"]}
            rows.setdefault(vname, {})["%g" % dl] = dict(
                command=cmd.replace(MARSNET, "target/release/marsnet"),
                tcm1_deterministic_m_s=t["TCM-1"], tcm2_deterministic_m_s=t["TCM-2"],
                tcm1_plus_tcm2_m_s=t["TCM-1"] + t["TCM-2"],
                tcm3_deterministic_m_s=t.get("TCM-3"),
                total_deterministic_m_s=r["total_dv_m_s"]["deterministic"],
                retarget=r["context"].get("retarget"))
    return rows


# ----------------------------------------------------------------------------------------
# Driver
# ----------------------------------------------------------------------------------------
def vec(v):
    return [float(x) for x in v]


def solve_scenario(name, log):
    t_start = time.time()
    sc = Scenario(name)
    mcmd, mres, d = injection_anchor(name)
    ti = sc.t_launch + d[:6, 0] * DAY
    P = d[:6, 1:]
    V = [np.polyval(np.polyder(np.polyfit(ti - ti[0], P[:, k], 4)), 0.0) for k in range(3)]
    pr = Problem(sc, ti[0], np.concatenate([P[0], V]))
    pr.build_nominal()
    pr.build_biased()
    tn = pr.term_nom
    nominal = dict(
        aimpoint_b_r_km=float(pr.aim_nom[0]), aimpoint_b_t_km=float(pr.aim_nom[1]),
        bplane_angle_deg=math.degrees(math.atan2(pr.aim_nom[0], pr.aim_nom[1])),
        tca_utc=tdb_to_utc_str(pr.aim_nom[2]), entry_utc=tdb_to_utc_str(tn["t_entry"]),
        vinf_km_s=pr.bp_nom["vinf"], entry_fpa_deg=tn["fpa"], entry_lat_deg=tn["entry_lat"],
        entry_lon_deg=tn["entry_lon"], landing_lat_deg=tn["land_lat"], landing_lon_deg=tn["land_lon"],
        edl_flight_s=float(tn["flight_s"]),
        injection_velocity_change_vs_marsnet_guess_m_s=vec((pr.v_inj_nom - pr.inj_x0[3:]) * 1e3),
        marsnet_design=dict(command=mcmd.replace(MARSNET, "target/release/marsnet"),
                            aimpoint=mres["aimpoint"], landing_touchdown=mres["landing"]["touchdown"],
                            bias_removal_dv_m_s=mres["bias"]["removal_dv_m_s"]))
    # heliocentric comparison with marsnet's nominal at TCM-1 / TCM-2 (its trajectory rows)
    for lab, t_k, x_k in (("tcm1", sc.t_tcm1, pr.x1_nom), ("tcm2", sc.t_tcm2, pr.x2_nom)):
        days = (t_k - sc.t_launch) / DAY
        i = int(np.argmin(np.abs(d[:, 0] - days)))
        nominal["position_minus_marsnet_%s_km" % lab] = float(np.linalg.norm(x_k[:3] - d[i, 1:]))
    biased = dict(b_r_km=pr.bp_bias["b_r"], b_t_km=pr.bp_bias["b_t"], tca_utc=tdb_to_utc_str(pr.bp_bias["tca"]),
                  full_model_closest_approach_utc=tdb_to_utc_str(pr.bias_true_ca[0]),
                  full_model_closest_approach_km=pr.bias_true_ca[1],
                  injection_dv_from_nominal_m_s=float(np.linalg.norm(pr.v_inj_bias - pr.v_inj_nom) * 1e3),
                  tcm1_position_offset_from_nominal_km=float(np.linalg.norm(pr.x1_bias[:3] - pr.x1_nom[:3])),
                  tcm1_velocity_offset_from_nominal_m_s=float(np.linalg.norm(pr.x1_bias[3:] - pr.x1_nom[3:]) * 1e3))
    log("%s nominal: B.R %.3f B.T %.3f entry %s land %.4f N %.4f E; biased %s" % (
        name, pr.aim_nom[0], pr.aim_nom[1], nominal["entry_utc"], tn["land_lat"], tn["land_lon"], biased))
    points = {}
    prev = {}
    order = [0.0, 46.5, 93.0, -46.5, -93.0]
    for dl in order:
        t0 = time.time()
        site = (pr.site_nom[0], (pr.site_nom[1] + dl) % 360.0)
        base = prev.get(math.copysign(abs(dl) - 46.5, dl) if dl != 0 else None)
        if base is None:
            base = prev.get(0.0)
        p0 = np.array(pr.aim_nom) if base is None else np.array(base["p"])
        p0[2] -= (dl - (0.0 if base is None else base["dl"])) * DEG / MARS_RATE
        p0 = pr.site_target(pr.bp_nom["vinf_vec"], site, p0)
        zero = prev.get(0.0)
        if base is None:
            g_b, g_n, g_z = (pr.x1_nom - pr.x1_bias)[3:], np.zeros(3), None
        elif base is zero:
            g_b, g_n, g_z = base["dv_b"], base["dv_n"], base["z"]
        else:  # linear extrapolation in D from 0 and +-46.5 deg
            g_b = 2 * base["dv_b"] - zero["dv_b"] if base["dv_b"] is not None else None
            g_n = 2 * base["dv_n"] if base["dv_n"] is not None else None
            g_z = 2 * base["z"] - zero["z"]
        fails = {}
        try:
            dv_b, p_b = pr.single_impulse(pr.x1_bias, site, g_b, p0)
        except (RuntimeError, NoEntry, ValueError, TypeError) as exc:
            dv_b, p_b, fails["single_impulse_from_biased"] = None, p0, str(exc)
        try:
            dv_n, p_n = pr.single_impulse(pr.x1_nom, site, g_n, p0)
        except (RuntimeError, NoEntry, ValueError, TypeError) as exc:
            dv_n, fails["single_impulse_from_nominal"] = None, str(exc)
        # start: the extrapolated neighbouring two-impulse solution when there is one,
        # else the single impulse
        z0 = g_z if g_z is not None else np.concatenate([dv_b * 1e3, [0.01, 0.0, 0.0]])
        z, p, info = pr.two_impulse(pr.x1_bias, site, z0, p_b)
        z0b = np.concatenate([0.2 * (z[:3] + z[3:]), 0.8 * (z[:3] + z[3:])])
        zb, pb, infob = pr.two_impulse(pr.x1_bias, site, z0b, p_b)
        e2e = pr.end_to_end(pr.x1_bias, z[:3], z[3:])
        e2e_single = pr.end_to_end(pr.x1_bias, dv_b * 1e3, np.zeros(3)) if dv_b is not None else None
        lat_km = (e2e["land_lat"] - site[0]) * DEG * sc.R
        lon_km = wrap180(e2e["land_lon"] - site[1]) * DEG * sc.R * math.cos(site[0] * DEG)
        prev[dl] = dict(p=p, dl=dl, dv_b=dv_b, dv_n=dv_n, z=z)
        nrm = lambda v: float(np.linalg.norm(v) * 1e3) if v is not None else None
        vc = lambda v: vec(v * 1e3) if v is not None else None
        n1, n2 = float(np.linalg.norm(z[:3])), float(np.linalg.norm(z[3:]))
        points["%g" % dl] = dict(
            delta_lon_deg=dl, site_lat_deg=site[0], site_lon_deg=site[1],
            dv1_m_s=n1, dv2_m_s=n2, dv1_plus_dv2_m_s=n1 + n2,
            dv1_icrf_m_s=vec(z[:3]), dv2_icrf_m_s=vec(z[3:]),
            second_start=dict(dv1_m_s=float(np.linalg.norm(zb[:3])), dv2_m_s=float(np.linalg.norm(zb[3:])),
                              sum_m_s=float(np.linalg.norm(zb[:3]) + np.linalg.norm(zb[3:])),
                              max_component_difference_m_s=float(np.max(np.abs(zb - z))),
                              iterations=len(infob["history"])),
            single_impulse_from_biased_m_s=nrm(dv_b), single_impulse_from_biased_icrf_m_s=vc(dv_b),
            single_impulse_from_nominal_m_s=nrm(dv_n), single_impulse_from_nominal_icrf_m_s=vc(dv_n),
            failures=fails,
            aimpoint_b_r_km=float(p[0]), aimpoint_b_t_km=float(p[1]), aimpoint_tca_utc=tdb_to_utc_str(p[2]),
            aimpoint_tca_shift_s=float(p[2] - pr.aim_nom[2]),
            entry_utc=tdb_to_utc_str(e2e["t_entry"]),
            entry_epoch_shift_s=float(e2e["t_entry"] - tn["t_entry"]),
            entry_lat_deg=e2e["entry_lat"], entry_lon_deg=e2e["entry_lon"],
            residuals_end_to_end=dict(fpa_deg=e2e["fpa"] - sc.fpa, land_lat_deg=e2e["land_lat"] - site[0],
                                      land_lon_deg=wrap180(e2e["land_lon"] - site[1]),
                                      land_north_km=lat_km, land_east_km=lon_km),
            residuals_single_impulse_end_to_end=None if e2e_single is None else dict(
                fpa_deg=e2e_single["fpa"] - sc.fpa, land_lat_deg=e2e_single["land_lat"] - site[0],
                land_lon_deg=wrap180(e2e_single["land_lon"] - site[1])),
            optimizer=dict(method="sequential convex programming (see docstring)",
                           iterations=len(info["history"]), history=info["history"],
                           kkt_residual=info["kkt_residual"], multipliers_m_s_per_scaled_unit=info["multipliers"],
                           constraint_scaling="B.R/1000 km, B.T/1000 km, TCA/3600 s",
                           bplane_residual_km_km_s=info["bplane_residual_km_km_s"]),
            seconds=time.time() - t0)
        log("%s %+6.1f: dv1 %.4f dv2 %.4f sum %.4f (2nd start %.4f) single(biased) %.4f single(nominal) %.4f "
            "entry shift %.1f s  resid fpa %.1e lat %.1e lon %.1e deg  kkt %.1e  %.1f s" % (
                name, dl, n1, n2, n1 + n2, points["%g" % dl]["second_start"]["sum_m_s"],
                nrm(dv_b) if dv_b is not None else float("nan"), nrm(dv_n) if dv_n is not None else float("nan"),
                e2e["t_entry"] - tn["t_entry"], e2e["fpa"] - sc.fpa, e2e["land_lat"] - site[0],
                wrap180(e2e["land_lon"] - site[1]), info["kkt_residual"], time.time() - t0))
    pts = {k: points[k] for k in ("%g" % x for x in DELTA_LONS)}
    asym = {}
    for a in ("46.5", "93"):
        df = lambda k: (pts[a][k] - pts["-" + a][k]) if None not in (pts[a][k], pts["-" + a][k]) else None
        asym[a] = dict(two_impulse_sum_m_s=df("dv1_plus_dv2_m_s"),
                       single_impulse_from_biased_m_s=df("single_impulse_from_biased_m_s"),
                       single_impulse_from_nominal_m_s=df("single_impulse_from_nominal_m_s"))
    return dict(nominal=nominal, biased=biased, points=pts, asymmetry_plus_minus_minus=asym,
                propagations=sc.n_prop, seconds=time.time() - t_start)


def main():
    os.makedirs(TMP, exist_ok=True)
    t0 = time.time()

    def log(msg):
        print("[%6.1f s] %s" % (time.time() - t0, msg), file=sys.stderr, flush=True)
    out = dict(
        description="Independent cross-check of marsnet `tcm mc` [mc.retarget] (TCM-1 landing-site "
                    "longitude moves): see scripts/crosscheck/retarget_crosscheck.py docstring.",
        settings=dict(rtol=RTOL, atol_km=ATOL, edl_rtol=EDL_RTOL, bplane_eval="nominal TCA - 8 h",
                      mars_centred_after="nominal TCA - 5 d", ephemeris="DE421 (PyPI de421 2008.1, jplephem)",
                      delta_lons_deg=DELTA_LONS),
        scenarios={}, marsnet={})
    for name in SCENARIOS:
        out["scenarios"][name] = solve_scenario(name, log)
        out["marsnet"][name] = marsnet_points(name)
        m = out["marsnet"][name]["as_configured"]
        out["marsnet"][name + "_asymmetry_plus_minus_minus"] = {
            a: dict(tcm1_plus_tcm2_m_s=m[a]["tcm1_plus_tcm2_m_s"] - m["-" + a]["tcm1_plus_tcm2_m_s"],
                    retarget_single_impulse_m_s=m[a]["retarget"]["dv_m_s"] - m["-" + a]["retarget"]["dv_m_s"])
            for a in ("46.5", "93")}
    out["marsnet_note"] = ("marsnet's numbers (labelled marsnet) are read from its summary.json after "
                           "the solution; nothing in the solution path uses them except the "
                           "pseudo-injection position (first row of `tcm design` trajectory.csv).")
    out["seconds"] = time.time() - t0
    with open(OUT_JSON, "w") as f:
        json.dump(out, f, indent=1, default=float)
    log("wrote %s" % OUT_JSON)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The entry loads of the default probe's nominal entry computed by AMAT.

AMAT, the Aerocapture Mission Analysis Tool (A. P. Girija et al., "AMAT: A Python package for
rapid conceptual design of aerocapture and atmospheric Entry, Descent, and Landing (EDL)
missions in a Jupyter environment", Journal of Open Source Software 6(67), 3710, 2021;
PyPI `AMAT`), is an entry code independent of marsnet and of loads_crosscheck.py: its
equations of motion are Vinh's 3-DOF equations in planet-relative spherical variables
(r, longitude, latitude, V, heading, flight-path angle) on a rotating oblate planet,
integrated by scipy's odeint (LSODA), with its own load functions (vehicle.py:
computeAccelerationLoad, computeDynPres, qStagConvective; heat load by cumulative trapezoid
on the output grid).

It is configured to the marsnet model (configs/scenarios/cerberus-network.toml):

* Planet('MARS') with RP = 3397.2 km, GM = 4.305e13 m^3/s^2, J2 = 0.001964, J3 = 0 (AMAT
  default 31.5e-6), OMEGA = 2 pi / (1.02595675 d) and the derived Vref, tau, OMEGAbar
  recomputed; h_thres = h_skip = 200 km (AMAT defaults 120 km would cut the atmosphere
  below the 125 km entry interface), h_trap = 0 (trajectory to the ground).
* Density: AMAT interpolates its table with scipy interp1d linearly (or cubically) in rho;
  the marsnet table is log-linear in altitude, and linear-in-rho interpolation differs from
  it by up to ~3e-4 mid-interval. So planet.density_int is replaced by the log-linear law of
  configs/atmospheres/marsgram2010-nominal.csv (0 above 200 km). Temperature and pressure
  (used only by AMAT's stagnation-pressure and Mach outputs, not by these loads) are dummies.
* Vehicle: mass 12 kg, reference area 1.2 m^2, beta 10 kg/m^2 (so C_D = m/(beta A) = 1 and
  the drag acceleration is rho V^2 / (2 beta)), L/D 0, angle of attack 0, nose radius 0.31 m.
* Entry state: h 125 km, latitude 7.5 deg, longitude 151 deg, planet-relative speed 6 km/s,
  flight-path angle -12 deg, heading psi = 90 - 80 = 10 deg (AMAT measures heading from east
  toward north: dtheta/dt = V cos(gamma) cos(psi) / (r cos(phi)); marsnet 80 deg from north
  toward east). Bank angle 0.
* Solver tolerance 1e-12 (odeint rtol = atol, nondimensional states), output grid dt = 0.01 s,
  500 s (the trajectory is cut at the first grid point below h_trap = 0).
* Sutton-Graves: AMAT's Mars constant is 1.8980e-4 (SI) against marsnet's 1.9027e-4; q_dot
  and the heat load are linear in k, so AMAT's values are rescaled by 1.9027/1.8980 (the
  raw values are kept in the JSON).
* Peaks: AMAT gives the loads on its 0.01 s output grid. A peak on a table node (a kink of
  the log-linear density) falls off linearly, so the grid maximum can be ~1e-5 low; each
  peak is therefore re-run with AMAT's own solveTrajectory from the grid point two steps
  before the grid maximum over 0.04 s on a 1e-5 s grid, and the maximum of AMAT's load
  functions on that grid taken.

Model difference left in: AMAT's heading equation (and its centrifugal and Coriolis terms)
divides by V (cos gamma + 1e-2) instead of V cos gamma, a regularisation against vertical
flight. Run 'exact_heading_equation' replaces it with cos gamma (a subclass overriding EOM,
everything else as shipped), so the difference between the two runs is that regularisation's
effect on the loads.

Run (its own venv: AMAT 2.3.0 pins numpy 1.26.2 and scipy 1.11.4, older than
requirements.txt):

    python3 -m venv /tmp/xl-venv
    /tmp/xl-venv/bin/pip install -r scripts/crosscheck/loads_amat_requirements.txt
    /tmp/xl-venv/bin/python scripts/crosscheck/loads_amat.py

Writes scripts/crosscheck/loads_amat.json (read by loads_crosscheck.py, which embeds it in
loads_reference.json). About 6 s.
"""

import json
import math
import os
import platform
import sys
import time
from importlib.metadata import version

import numpy as np
import scipy
from AMAT.planet import Planet
from AMAT.vehicle import Vehicle

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
ATMOS_CSV = os.path.join(REPO, "configs", "atmospheres", "marsgram2010-nominal.csv")
OUT_JSON = os.path.join(HERE, "loads_amat.json")

K_MARSNET = 1.9027e-4
K_AMAT = 1.8980e-4
TOL = 1e-12
DT_S = 0.01
T_MAX_S = 500.0
FINE_DT_S = 1e-5
FINE_SPAN_STEPS = 4
CONFIG = dict(radius_m=3397.2e3, gm_m3_s2=4.305e13, j2=0.001964, j3=0.0,
              rotation_period_days=1.02595675, mass_kg=12.0, area_m2=1.2, beta_kg_m2=10.0,
              lift_to_drag=0.0, nose_radius_m=0.31, h0_km=125.0, lat_deg=7.5, lon_deg=151.0,
              v0_km_s=6.0, heading_from_east_deg=10.0, fpa_deg=-12.0, bank_deg=0.0)


def load_table(path):
    alts, rhos = [], []
    header = None
    with open(path) as fh:
        for line in fh:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if header is None:
                header = line.split(",")
                continue
            a, d = line.split(",")[:2]
            alts.append(float(a))
            rhos.append(float(d))
    return np.array(alts), np.log(np.array(rhos))


TAB_H, TAB_LN = load_table(ATMOS_CSV)


def density_loglinear(h):
    """The marsnet table law: log-linear in altitude, 0 above the top, bottom value below."""
    h = np.asarray(h, dtype=float)
    rho = np.exp(np.interp(h, TAB_H, TAB_LN))
    return np.where(h > TAB_H[-1], 0.0, rho)


def mars():
    p = Planet("MARS")
    p.RP = CONFIG["radius_m"]
    p.GM = CONFIG["gm_m3_s2"]
    p.J2 = CONFIG["j2"]
    p.J3 = CONFIG["j3"]
    p.OMEGA = 2.0 * math.pi / (CONFIG["rotation_period_days"] * 86400.0)
    p.Vref = math.sqrt(p.GM / p.RP)
    p.tau = p.RP / p.Vref
    p.OMEGAbar = p.OMEGA * p.tau
    p.h_thres = p.h_skip = float(TAB_H[-1])
    p.h_trap = 0.0
    p.density_int = density_loglinear
    p.temp_int = p.pressure_int = lambda h: np.ones_like(np.asarray(h, dtype=float))
    p.sonic_int = lambda h: np.full_like(np.asarray(h, dtype=float), 1e20)
    return p


class ExactHeadingVehicle(Vehicle):
    """AMAT's EOM with V cos(gamma) in place of V (cos(gamma) + 1e-2) in the heading equation."""

    def EOM(self, y, t, delta):
        rbar, theta, phi, vbar, psi, gamma, drangebar = y
        P = self.planetObj
        cg, sg = np.cos(gamma), np.sin(gamma)
        w2 = P.OMEGAbar ** 2
        cfpsi = (-w2 * rbar / (vbar * cg)) * np.sin(phi) * np.cos(phi) * np.cos(psi)
        copsi = 2.0 * P.OMEGAbar * ((sg / cg) * np.cos(phi) * np.sin(psi) - np.sin(phi))
        return [
            vbar * sg,
            (vbar * cg * np.cos(psi)) / (rbar * np.cos(phi)),
            (vbar * cg * np.sin(psi)) / rbar,
            self.a_sbar(rbar, theta, phi, vbar, delta) + self.gsbar(rbar, phi, gamma, psi)
            + self.cfvbar(rbar, phi, vbar, psi, gamma),
            (self.a_wbar(rbar, theta, phi, vbar, delta) + self.gwbar(rbar, phi, gamma, psi))
            / (vbar * cg) - (vbar / rbar) * cg * np.cos(psi) * np.tan(phi) + cfpsi + copsi,
            (self.a_nbar(rbar, theta, phi, vbar, delta) + self.gnbar(rbar, phi, gamma, psi))
            / vbar + (vbar / rbar) * cg + self.cfgammabar(rbar, phi, vbar, psi, gamma)
            + self.cogammabar(rbar, phi, vbar, psi, gamma),
            vbar * cg,
        ]


def make_vehicle(cls, planet):
    c = CONFIG
    v = cls("probe", c["mass_kg"], c["beta_kg_m2"], c["lift_to_drag"], c["area_m2"], 0.0,
            c["nose_radius_m"], planet)
    v.setInitialState(c["h0_km"], c["lon_deg"], c["lat_deg"], c["v0_km_s"],
                      c["heading_from_east_deg"], c["fpa_deg"], 0.0, 0.0)
    v.setSolverParams(TOL)
    return v


def load_arrays(v, r, theta, phi, speed):
    """AMAT's own load functions on dimensional arrays: g, q (Pa), q_dot (W/cm^2, AMAT k)."""
    delta = math.radians(CONFIG["bank_deg"])
    n = len(r)
    g = v.computeAccelerationLoad(None, r, theta, phi, speed, n, delta)
    q = v.computeDynPres(r, speed)
    qdot = v.qStagConvective(r, speed)
    return g, q, qdot


def refined_peak(v, i):
    """Re-run AMAT from grid point i - 2 over FINE_SPAN_STEPS grid steps on a FINE_DT_S grid.
    Returns the dimensional fine arrays (t, r, theta, phi, V) and their loads."""
    P = v.planetObj
    j = max(i - 2, 0)
    x0 = P.nonDimState(v.rc[j], v.thetac[j], v.phic[j], v.vc[j], v.psic[j], v.gammac[j],
                       v.drangec[j])
    tbar, rbar, th, ph, vbar, psi, gam, dr = v.solveTrajectory(
        *x0, FINE_SPAN_STEPS * DT_S, FINE_DT_S, math.radians(CONFIG["bank_deg"]))
    t, r, th, ph, sp, psi, gam, dr = P.dimensionalize(tbar, rbar, th, ph, vbar, psi, gam, dr)
    t = t + v.tc[j]
    return (t, r, th, ph, sp), load_arrays(v, r, th, ph, sp)


def run(cls):
    planet = mars()
    v = make_vehicle(cls, planet)
    t0 = time.perf_counter()
    v.propogateEntry(T_MAX_S, DT_S, CONFIG["bank_deg"])
    elapsed = time.perf_counter() - t0
    scale = K_MARSNET / K_AMAT
    g, q, qdot = load_arrays(v, v.rc, v.thetac, v.phic, v.vc)
    out = dict(exitflag=float(v.exitflag), n_grid=len(v.tc), t_last_grid_s=float(v.tc[-1]),
               h_last_grid_m=float(v.rc[-1] - planet.RP), propagation_seconds=elapsed)
    for name, arr, idx in (("deceleration", g, 0), ("dynamic_pressure", q, 1),
                           ("heat_rate", qdot, 2)):
        i = int(np.argmax(arr))
        (tf, rf, *_), loads = refined_peak(v, i)
        k = int(np.argmax(loads[idx]))
        out[f"{name}_grid"] = dict(value=float(arr[i]), time_s=float(v.tc[i]),
                                   altitude_km=float((v.rc[i] - planet.RP) / 1e3))
        out[f"{name}_refined"] = dict(value=float(loads[idx][k]), time_s=float(tf[k]),
                                      altitude_km=float((rf[k] - planet.RP) / 1e3))
    out["peak_deceleration_g"] = out["deceleration_refined"]["value"]
    out["peak_deceleration_time_s"] = out["deceleration_refined"]["time_s"]
    out["peak_deceleration_altitude_km"] = out["deceleration_refined"]["altitude_km"]
    out["peak_dynamic_pressure_pa"] = out["dynamic_pressure_refined"]["value"]
    out["peak_dynamic_pressure_time_s"] = out["dynamic_pressure_refined"]["time_s"]
    out["peak_heat_rate_w_cm2_amat_k"] = out["heat_rate_refined"]["value"]
    out["peak_heat_rate_w_cm2"] = out["heat_rate_refined"]["value"] * scale
    out["peak_heat_rate_time_s"] = out["heat_rate_refined"]["time_s"]
    out["heat_load_j_cm2_amat_k"] = float(v.heatload[-1])
    out["heat_load_j_cm2"] = float(v.heatload[-1]) * scale
    return out


def main():
    t_start = time.perf_counter()
    print(f"Python {platform.python_version()}, AMAT {version('AMAT')}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}")
    shipped = run(Vehicle)
    exact = run(ExactHeadingVehicle)
    out = dict(
        description="AMAT (Girija et al. 2021) run of the default probe's nominal entry, "
                    "configured to the marsnet model; see the loads_amat.py docstring.",
        software=dict(python=platform.python_version(), amat=version("AMAT"),
                      numpy=np.__version__, scipy=scipy.__version__),
        config=CONFIG,
        solver=dict(integrator="scipy odeint (LSODA) via AMAT propogateEntry", tol=TOL,
                    output_grid_s=DT_S, peak_refinement=f"AMAT solveTrajectory re-run over "
                    f"{FINE_SPAN_STEPS * DT_S:g} s on a {FINE_DT_S:g} s grid",
                    heat_load="AMAT cumtrapz on the output grid, to the last grid point "
                              "above the ground"),
        sutton_graves=dict(k_amat_si=K_AMAT, k_marsnet_si=K_MARSNET,
                           rescale=K_MARSNET / K_AMAT,
                           note="heat rate and heat load rescaled by k_marsnet / k_amat"),
        as_shipped=shipped,
        exact_heading_equation=exact,
    )
    out["heading_regularisation_effect_rel"] = {
        k: shipped[k] / exact[k] - 1.0
        for k in ("peak_deceleration_g", "peak_dynamic_pressure_pa", "peak_heat_rate_w_cm2",
                  "heat_load_j_cm2")}
    out["total_runtime_s"] = time.perf_counter() - t_start
    with open(OUT_JSON, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    for name, d in (("as shipped", shipped), ("exact heading eq.", exact)):
        print(f"{name}: exitflag {d['exitflag']}, last grid {d['t_last_grid_s']:.2f} s at "
              f"{d['h_last_grid_m']:.1f} m")
        for k in ("peak_deceleration_g", "peak_deceleration_time_s",
                  "peak_deceleration_altitude_km", "peak_dynamic_pressure_pa",
                  "peak_dynamic_pressure_time_s", "peak_heat_rate_w_cm2",
                  "peak_heat_rate_time_s", "heat_load_j_cm2"):
            print(f"  {k:32s} {d[k]:.12g}")
    print("regularisation effect (shipped / exact - 1): " + ", ".join(
        f"{k} {v:+.2e}" for k, v in out["heading_regularisation_effect_rel"].items()))
    print(f"wrote {OUT_JSON}; {out['total_runtime_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

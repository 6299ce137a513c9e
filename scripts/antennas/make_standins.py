#!/usr/bin/env python3
"""Write the stand-in antenna gain patterns shipped in configs/antennas/.

Usage: python3 scripts/antennas/make_standins.py [OUTPUT_DIR]   (default: configs/antennas)

The real InSight / MRO / MarCO / Green Bank patterns used by Wallace et al. ("Orbiters,
CubeSats, and Radio Telescopes, Oh My; EDL Communications for the 2018 InSight Mars Lander")
are not public. Every pattern written here is an ASSUMPTION: a smooth analytic shape chosen to
have the qualitative features described in configs/antennas/README.md, with the shape
parameters defined below. Only numpy is needed. The output is deterministic (no randomness), so
re-running the script reproduces the committed CSVs byte for byte.

Formats (read by marsnet_linkbudget::pattern::GainPattern::from_csv):
  cone_deg,gain_dbic            axisymmetric, one row per cone angle 0..180
  cone_deg,clock_deg,gain_dbic  long format, every (cone, clock) grid pair once
Gains are in dBic (dBi for the dish), rounded to 0.001 dB.
"""
import os
import sys

import numpy as np

C_M_S = 299_792_458.0
UHF_HZ = 401.6e6
COMMAND = "python3 scripts/antennas/make_standins.py"


# ---------------------------------------------------------------- InSight backshell WPA
# The WPA stand-in's parameters, one group per feature of the pattern (each feature a function
# below taking its group).
WPA = dict(
    grid=dict(cone_step_deg=5.0, clock_step_deg=10.0),
    # Broad main pattern B(cone) = peak - curvature * ((cone - peak_cone) / width)^2 (dB): wide
    # enough to stay within ~8 dB of the peak out to the 135 deg field of view that Wallace et
    # al. give ("can see everywhere except 'through' the heatshield").
    lobe=dict(peak_dbic=3.0, peak_cone_deg=60.0, curvature_db=9.0, width_deg=80.0),
    # Chute-can (parachute canister) null on the backshell axis: Gaussian in cone, depth chosen
    # so that G(0) = null_dbic.
    chute=dict(null_dbic=-15.0, sigma_deg=6.0),
    # Heat-shield blockage: logistic blend to a floor, centred beyond the 135 deg field of view;
    # G -> floor_dbic beyond ~145 deg.
    heat=dict(floor_dbic=-25.0, center_deg=140.0, width_deg=2.5),
    # Mild clock ripple ripple_db * cos(2 clock) * sin(cone).
    ripple_db=0.3,
    # Panel-edge lows near 45 deg cone: Gaussian in clock (FWHM ~15 deg) and cone; one
    # (clock deg, depth dB) per edge, 240 = mismatch.
    edges=dict(cone_deg=45.0, cone_sigma_deg=12.0, clock_fwhm_deg=15.0,
               lows=((0.0, 4.0), (120.0, 5.0), (240.0, 15.0))),
)


def lobe_db(cone, peak_dbic, peak_cone_deg, curvature_db, width_deg):
    """The broad main lobe B(cone), dBic."""
    lobe = (cone - peak_cone_deg) / width_deg
    return peak_dbic - curvature_db * lobe**2


def edge_dips_db(cone, clock, cone_deg, cone_sigma_deg, clock_fwhm_deg, lows):
    """The panel-edge lows, dB below the lobe: Gaussian in clock about each edge, times a
    Gaussian in cone times sin(cone)/sin(edge cone) (1 at the edge cone, 0 at the poles)."""
    sigma_clock = clock_fwhm_deg / (2.0 * np.sqrt(2.0 * np.log(2.0)))
    cone_w = (
        np.exp(-0.5 * ((cone - cone_deg) / cone_sigma_deg) ** 2)
        * np.sin(np.radians(cone))
        / np.sin(np.radians(cone_deg))
    )
    dips = np.zeros_like(cone + clock)
    for centre, depth in lows:
        d = (clock - centre + 180.0) % 360.0 - 180.0  # wrapped clock offset
        dips = dips + depth * cone_w * np.exp(-0.5 * (d / sigma_clock) ** 2)
    return dips


def chute_null_db(cone, lobe, null_dbic, sigma_deg):
    """The chute-can null, dB below the lobe: its depth makes the total at cone 0 null_dbic
    (the ripple is ~0 there)."""
    depth = lobe_db(0.0, **lobe) - null_dbic
    return depth * np.exp(-0.5 * (cone / sigma_deg) ** 2)


def heat_shield_blend(cone, upper, floor_dbic, center_deg, width_deg):
    """`upper` blended logistically into the heat-shield floor, dBic."""
    w = 1.0 / (1.0 + np.exp(-(cone - center_deg) / width_deg))
    return (1.0 - w) * upper + w * floor_dbic


def wpa_gain(cone, clock, p=WPA):
    """G(cone, clock) in dBic of the WPA stand-in (arrays in degrees)."""
    # sin(cone) keeps the poles (cone 0 and 180) single-valued.
    ripple = p["ripple_db"] * np.cos(np.radians(2.0 * clock)) * np.sin(np.radians(cone))
    dips = edge_dips_db(cone, clock, **p["edges"])
    chute = chute_null_db(cone, p["lobe"], **p["chute"])
    upper = lobe_db(cone, **p["lobe"]) + ripple - dips - chute
    return heat_shield_blend(cone, upper, **p["heat"])


# ---------------------------------------------------------------- axisymmetric helices / loop
def power_law(cone, g0, a, ref_deg, q, floor):
    """max(g0 - a (cone/ref)^q, floor), dBic: equals g0 - a at cone = ref."""
    return np.maximum(g0 - a * (cone / ref_deg) ** q, floor)


# Lander UHF helix: +7 at 0, -5 at 90 (a = 12 at ref 90); q = 2.2 puts 120 deg at -15.6.
LANDER_HELIX = dict(g0=7.0, a=12.0, ref_deg=90.0, q=2.2, floor=-25.0)
# MRO Electra UHF helix: +5 at 0, -10 at 90 (a = 15); q = ln 3 / ln 1.5 puts 60 deg at 0.
MRO_HELIX = dict(g0=5.0, a=15.0, ref_deg=90.0, q=float(np.log(3.0) / np.log(1.5)), floor=-25.0)
# MarCO UHF loop/patch: +2 at 0, -3 at 80 (a = 5); q = ln 2.4 / ln 1.5 puts 120 deg at -10,
# and the back hemisphere stays at the -10 floor.
MARCO_UHF = dict(g0=2.0, a=5.0, ref_deg=80.0, q=float(np.log(2.4) / np.log(1.5)), floor=-10.0)

# ---------------------------------------------------------------- 100 m dish at UHF
DISH = dict(diameter_m=100.0, efficiency=0.6, frequency_hz=UHF_HZ, floor_dbi=-10.0)


def dish_params(p=DISH):
    lam = C_M_S / p["frequency_hz"]
    peak = 10.0 * np.log10(p["efficiency"] * (np.pi * p["diameter_m"] / lam) ** 2)
    hpbw_deg = 70.0 * lam / p["diameter_m"]
    return lam, peak, hpbw_deg


def dish_gain(cone, p=DISH):
    """Gaussian main lobe G0 - 12 (cone / HPBW)^2 (3 dB down at HPBW/2), floor at -10 dBi."""
    _, peak, hpbw = dish_params(p)
    return np.maximum(peak - 12.0 * (cone / hpbw) ** 2, p["floor_dbi"])


def dish_cones():
    fine = np.round(np.arange(0.0, 2.0 + 1e-9, 0.01), 2)
    coarse = np.array([2.5, 3.0, 4.0, 5.0] + list(np.arange(10.0, 180.0 + 1e-9, 5.0)))
    return np.concatenate([fine, coarse])


# ---------------------------------------------------------------- writing
def fmt(x):
    s = f"{x:.3f}"
    return "0.000" if s == "-0.000" else s


def num(x):
    return f"{x:g}"


def write(path, comments, header, rows):
    with open(path, "w", newline="\n") as f:
        for c in comments:
            f.write(f"# {c}\n" if c else "#\n")
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(r) + "\n")


def stand_in_note(name):
    return [
        "STAND-IN (ASSUMPTION): the real pattern is not public; shape chosen to match the",
        "qualitative features described in configs/antennas/README.md.",
        f"Generated by: {COMMAND}  ({name})",
    ]


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)

    # WPA, long format.
    grid, lobe, heat, edge = WPA["grid"], WPA["lobe"], WPA["heat"], WPA["edges"]
    cones = np.arange(0.0, 180.0 + 1e-9, grid["cone_step_deg"])
    clocks = np.arange(0.0, 360.0 - 1e-9, grid["clock_step_deg"])
    cc, kk = np.meshgrid(cones, clocks, indexing="ij")
    g = wpa_gain(cc, kk)
    rows = [
        (num(c), num(k), fmt(g[i, j]))
        for i, c in enumerate(cones)
        for j, k in enumerate(clocks)
    ]
    edges = ", ".join(f"clock {c:g} deg: {d:g} dB" for c, d in edge["lows"])
    null_from = heat["center_deg"] + 2.0 * heat["width_deg"]
    write(
        os.path.join(out_dir, "wpa_insight_standin.csv"),
        [
            "InSight backshell wrap-around patch antenna (WPA), UHF 401.6 MHz, gain G(cone, clock) in dBic.",
            "Cone from the backshell axis (0 = parachute-can direction, 180 = through the heat shield);",
            "clock about that axis from the antenna-frame reference (arbitrary for this stand-in).",
            *stand_in_note("wpa_insight_standin.csv"),
            f"Shape: broad lobe {lobe['peak_dbic']:g} - {lobe['curvature_db']:g} ((cone - {lobe['peak_cone_deg']:g}) / "
            f"{lobe['width_deg']:g})^2 dBic, chute-can null {WPA['chute']['null_dbic']:g} dBic at cone 0,",
            f"heat-shield null: logistic blend centred at {heat['center_deg']:g} deg (width "
            f"{heat['width_deg']:g} deg) to a {heat['floor_dbic']:g} dBic floor "
            f"(<= {np.ceil(10.0 * g[cones >= null_from].max()) / 10.0:.1f} dBic from {null_from:g} deg on),",
            f"panel-edge lows at cone {edge['cone_deg']:g} deg ({edges}; 240 = mismatch null).",
            f"Grid: cone 0..180 every {grid['cone_step_deg']:g} deg x clock 0..350 every {grid['clock_step_deg']:g} deg.",
        ],
        "cone_deg,clock_deg,gain_dbic",
        rows,
    )

    # Axisymmetric patterns on 0..180 every 1 deg.
    cones1 = np.arange(0.0, 180.0 + 1e-9, 1.0)
    for name, what, par in [
        (
            "lander_helix_standin.csv",
            "InSight lander UHF helix, 401.6 MHz, axisymmetric gain G(cone) in dBic, cone from boresight.",
            LANDER_HELIX,
        ),
        (
            "mro_helix_standin.csv",
            "MRO Electra UHF nadir helix, 401.6 MHz, axisymmetric gain G(cone) in dBic, cone from boresight (nadir).",
            MRO_HELIX,
        ),
        (
            "marco_uhf_standin.csv",
            "MarCO UHF receive antenna (small loop/patch), 401.6 MHz, axisymmetric gain G(cone) in dBic.",
            MARCO_UHF,
        ),
    ]:
        g = power_law(cones1, **par)
        write(
            os.path.join(out_dir, name),
            [
                what,
                *stand_in_note(name),
                "Shape: G = max(g0 - a (cone/ref)^q, floor) with "
                + ", ".join(f"{k} = {v:.6g}" for k, v in par.items())
                + ".",
                "Grid: cone 0..180 every 1 deg.",
            ],
            "cone_deg,gain_dbic",
            [(num(c), fmt(x)) for c, x in zip(cones1, g)],
        )

    # 100 m dish.
    lam, peak, hpbw = dish_params()
    cones_d = dish_cones()
    g = dish_gain(cones_d)
    write(
        os.path.join(out_dir, "dish_100m_standin.csv"),
        [
            "100 m radio telescope (Green Bank-class) at 401.6 MHz, axisymmetric gain G(cone) in dBi, cone from boresight.",
            *stand_in_note("dish_100m_standin.csv"),
            f"Shape: peak G0 = 10 log10(eta (pi D / lambda)^2) = {peak:.3f} dBi (D = {DISH['diameter_m']:g} m, "
            f"eta = {DISH['efficiency']:g}, lambda = {lam:.6f} m);",
            f"Gaussian main lobe G0 - 12 (cone/HPBW)^2 with HPBW = 70 lambda / D = {hpbw:.5f} deg, floor "
            f"{DISH['floor_dbi']:g} dBi (reached at {hpbw * np.sqrt((peak - DISH['floor_dbi']) / 12.0):.3f} deg).",
            "Only cone <= a few degrees matters (the dish tracks Mars). Grid: 0..2 deg every 0.01 deg, then coarser.",
        ],
        "cone_deg,gain_dbic",
        [(num(c), fmt(x)) for c, x in zip(cones_d, g)],
    )


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.normpath(os.path.join(here, "..", "..", "configs", "antennas"))
    main(sys.argv[1] if len(sys.argv) > 1 else default)

#!/usr/bin/env python3
"""Write the DE421 reference for the direct-to-Earth (DTE) geometry test (crates/linkbudget/tests/dte_de421.rs).

Independent of the Rust code: the Earth side is skyfield's (its own IAU 2000A/2006 precession-
nutation, UT1 from the IERS table bundled with skyfield, WGS84, light-time iteration); the Mars
side is the IAU 2015 Mars rotation implemented here from the NAIF ``pck00011.tpc`` arrays. The
ephemeris is JPL DE421 (``de421.bsp`` from the PyPI package ``skyfield-data``, located as
``scripts/de421/bsp_path.py`` does). Nothing is downloaded at run time.

Quantities, for every epoch (UTC):

(a) Mars at the Earth stations Green Bank (38.4331 N, 79.8398 W, 824 m) and Effelsberg
    (50.5248 N, 6.8836 E, 417 m), WGS84 geodetic, heights above the ellipsoid:
    ``(earth + station).at(t).observe(mars)`` is the *astrometric* position (light time
    iterated by skyfield: Mars at t - tau, the station at t, barycentric ICRF; no aberration,
    no gravitational deflection), turned into the station's horizon frame with
    ``astrometric.frame_latlon(station)`` (skyfield's GCRS -> ITRS rotation then the geodetic
    east-north-up axes). This is the geometric elevation above the WGS84 *geodetic* horizon
    with light time, no refraction. Azimuth from north through east. ``.altaz()`` is refused by
    skyfield on astrometric positions (it wants ``.apparent()``, which would add aberration);
    frame_latlon on the station is the same rotation without aberration.
    Also the one-way light time tau (s) to Green Bank.
(b) The sub-Mars point: ``wgs84.subpoint_of(earth.at(t).observe(mars))``, the geodetic
    latitude/longitude of the point on the WGS84 ellipsoid whose normal passes through the
    geocentric astrometric Mars (Mars at the geodetic zenith there), and the geocentric light
    time.
(c) The Earth seen from the InSight site on Mars: planetocentric latitude 4.502 N, east longitude
    135.623 E, on the IAU 2015 Mars ellipsoid (pck00011 BODY499_RADII: 3396.19, 3396.19,
    3376.20 km), height 0. The site's ICRF position at t is Mars(t) + R(t)^T r_bf with R the
    ICRF -> IAU_MARS rotation at t; the Earth is taken at t - tau with
    |r_earth(t - tau) - r_site(t)| = c tau iterated here to 1e-9 s (receive-time convention:
    the Earth as seen from the site at t). Elevation above the site's horizon with the
    ellipsoid normal as "up" (planetographic vertical), and also with the radial direction as
    "up" (planetocentric vertical; the two verticals differ by 0.053 deg at 4.5 deg latitude);
    azimuth from north (towards the Mars north pole) through east, in the normal's horizon.

IAU 2015 Mars rotation (Archinal et al. 2018, Celest. Mech. Dyn. Astr. 130:22; NAIF pck00011):
    alpha0 = 317.269202 - 0.10927547 T + sum_i RA_i  sin(theta_i)
    delta0 =  54.432516 - 0.05827105 T + sum_i DEC_i cos(theta_i)
    W      = 176.049863 + 350.891982443297 d + sum_i PM_i sin(theta_i)
    theta_i = A_i + B_i T, the 26 (A_i, B_i) pairs of BODY4_NUT_PREC_ANGLES (degrees,
    degrees/century), the coefficient arrays BODY499_NUT_PREC_RA/DEC/PM as in the kernel
    (leading zeros included), T Julian centuries and d days of TDB from J2000.
    ICRF -> body-fixed R = R3(W) R1(90 deg - delta0) R3(90 deg + alpha0), frame rotations.

Epochs: 2018-11-26 19:30 to 20:00 UTC every minute (InSight EDL, ~19:39-19:50 UTC at Earth),
and 19:40 UTC on every day 2018-05-05 .. 2018-06-08 (the launch period).

Output: crates/linkbudget/tests/data/dte_reference.csv, '#' header lines then one row per epoch.

Usage:
    python3 -m venv /tmp/dtevenv
    /tmp/dtevenv/bin/pip install -r scripts/dte/requirements.txt
    /tmp/dtevenv/bin/python scripts/dte/make_reference.py
"""

import os
import sys

import numpy as np
import skyfield
import skyfield_data
from skyfield.api import load, load_file, wgs84

C_M_S = 299792458.0
DEG = np.pi / 180.0

STATIONS = [
    # name, geodetic latitude deg, east longitude deg, height above WGS84 m
    ("green_bank", 38.4331, -79.8398, 824.0),
    ("effelsberg", 50.5248, 6.8836, 417.0),
]

INSIGHT_LAT_DEG = 4.502  # planetocentric
INSIGHT_LON_DEG = 135.623  # east
MARS_RADII_KM = (3396.19, 3396.19, 3376.20)  # pck00011 BODY499_RADII

# --- NAIF pck00011.tpc, Mars (IAU 2015) -------------------------------------------------------
BODY499_POLE_RA = (317.269202, -0.10927547, 0.0)
BODY499_POLE_DEC = (54.432516, -0.05827105, 0.0)
BODY499_PM = (176.049863, 350.891982443297, 0.0)
BODY499_NUT_PREC_RA = [0.0] * 10 + [0.000068, 0.000238, 0.000052, 0.000009, 0.419057]
BODY499_NUT_PREC_DEC = [0.0] * 15 + [0.000051, 0.000141, 0.000031, 0.000005, 1.591274]
BODY499_NUT_PREC_PM = [0.0] * 20 + [0.000145, 0.000157, 0.000040, 0.000001, 0.000001, 0.584542]
BODY4_NUT_PREC_ANGLES = [
    (190.72646643, 15917.10818695),
    (21.46892470, 31834.27934054),
    (332.86082793, 19139.89694742),
    (394.93256437, 38280.79631835),
    (189.63271560, 41215158.18420050),
    (121.46893664, 660.22803474),
    (231.05028581, 660.99123540),
    (251.37314025, 1320.50145245),
    (217.98635955, 38279.96125550),
    (196.19729402, 19139.83628608),
    (198.991226, 19139.4819985),
    (226.292679, 38280.8511281),
    (249.663391, 57420.7251593),
    (266.183510, 76560.6367950),
    (79.398797, 0.5042615),
    (122.433576, 19139.9407476),
    (43.058401, 38280.8753272),
    (57.663379, 57420.7517205),
    (79.476401, 76560.6495004),
    (166.325722, 0.5042615),
    (129.071773, 19140.0328244),
    (36.352167, 38281.0473591),
    (56.668646, 57420.9295360),
    (67.364003, 76560.2552215),
    (104.792680, 95700.4387578),
    (95.391654, 0.5042615),
]


def bsp_path():
    """de421.bsp inside the skyfield-data package (as scripts/de421/bsp_path.py)."""
    path = os.path.join(os.path.dirname(os.path.abspath(skyfield_data.__file__)), "data", "de421.bsp")
    if not os.path.isfile(path):
        sys.exit("de421.bsp not found in the skyfield-data package (expected %s)" % path)
    return path


def mars_angles_deg(jd_tdb):
    """IAU 2015 (alpha0, delta0, W) of Mars in degrees at a TDB Julian date (pck00011 form)."""
    d = jd_tdb - 2451545.0
    t = d / 36525.0
    theta = np.array([(a + b * t) * DEG for a, b in BODY4_NUT_PREC_ANGLES])
    ra = np.array(BODY499_NUT_PREC_RA)
    dec = np.array(BODY499_NUT_PREC_DEC)
    pm = np.array(BODY499_NUT_PREC_PM)
    alpha = BODY499_POLE_RA[0] + BODY499_POLE_RA[1] * t + BODY499_POLE_RA[2] * t * t
    alpha += np.sum(ra * np.sin(theta[: len(ra)]))
    delta = BODY499_POLE_DEC[0] + BODY499_POLE_DEC[1] * t + BODY499_POLE_DEC[2] * t * t
    delta += np.sum(dec * np.cos(theta[: len(dec)]))
    w = BODY499_PM[0] + np.fmod(BODY499_PM[1] * d, 360.0) + BODY499_PM[2] * d * d
    w += np.sum(pm * np.sin(theta[: len(pm)]))
    return alpha, delta, np.fmod(w, 360.0)


def rot1(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def rot3(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def icrf_to_iau_mars(jd_tdb):
    alpha, delta, w = mars_angles_deg(jd_tdb)
    return rot3(w * DEG) @ rot1((90.0 - delta) * DEG) @ rot3((90.0 + alpha) * DEG)


def insight_site_bf_m():
    """Body-fixed position (m), ellipsoid-normal and radial unit vectors of the InSight site."""
    a = MARS_RADII_KM[0] * 1e3
    b = MARS_RADII_KM[2] * 1e3
    lat, lon = INSIGHT_LAT_DEG * DEG, INSIGHT_LON_DEG * DEG
    radial = np.array([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)])
    r = 1.0 / np.sqrt((np.cos(lat) / a) ** 2 + (np.sin(lat) / b) ** 2)
    pos = r * radial
    normal = np.array([pos[0] / a**2, pos[1] / a**2, pos[2] / b**2])
    return pos, normal / np.linalg.norm(normal), radial


def earth_from_insight(ts, earth, mars, t):
    """(elevation normal-up deg, elevation radial-up deg, azimuth deg, light time s)."""
    jd = t.tdb
    m = icrf_to_iau_mars(jd)
    pos_bf, normal_bf, radial_bf = insight_site_bf_m()
    site = mars.at(t).position.m + m.T @ pos_bf  # barycentric ICRF, m
    tau = 0.0
    for _ in range(20):
        te = ts.tdb_jd(jd - tau / 86400.0)
        rel = earth.at(te).position.m - site
        new_tau = np.linalg.norm(rel) / C_M_S
        done = abs(new_tau - tau) < 1e-9
        tau = new_tau
        if done:
            break
    else:
        sys.exit("light time did not converge")
    u = m @ (rel / np.linalg.norm(rel))  # body-fixed unit vector site -> Earth
    el_n = np.degrees(np.arcsin(np.dot(u, normal_bf)))
    el_r = np.degrees(np.arcsin(np.dot(u, radial_bf)))
    z = np.array([0.0, 0.0, 1.0])
    east = np.cross(z, normal_bf)
    east /= np.linalg.norm(east)
    north = np.cross(normal_bf, east)
    az = np.degrees(np.arctan2(np.dot(u, east), np.dot(u, north))) % 360.0
    return el_n, el_r, az, tau


def epochs(ts):
    out = []
    for minute in range(31):
        total = 30 + minute
        out.append((2018, 11, 26, 19 + total // 60, total % 60))
    for day in range(35):
        out.append(("may_june", day))
    result = []
    for e in out:
        if e[0] == "may_june":
            t = ts.utc(2018, 5, 5 + e[1], 19, 40, 0)  # skyfield normalises day overflow
        else:
            t = ts.utc(e[0], e[1], e[2], e[3], e[4], 0)
        result.append(t)
    return result


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = os.path.join(root, "crates", "linkbudget", "tests", "data", "dte_reference.csv")
    ts = load.timescale(builtin=True)  # skyfield's bundled UT1/leap-second tables, no download
    planets = load_file(bsp_path())
    earth, mars = planets["earth"], planets["mars"]
    stations = [(n, wgs84.latlon(lat, lon, elevation_m=h)) for n, lat, lon, h in STATIONS]

    rows = []
    worst_aberr = 0.0
    for t in epochs(ts):
        row = [t.utc_strftime("%Y-%m-%dT%H:%M:%SZ"), "%.9f" % t.tdb]
        for i, (_, st) in enumerate(stations):
            ast = (earth + st).at(t).observe(mars)
            alt, az, _ = ast.frame_latlon(st)
            row += ["%.6f" % alt.degrees, "%.6f" % (az.degrees % 360.0)]
            if i == 0:
                row.append("%.6f" % (ast.light_time * 86400.0))
            # Sanity check on the azimuth convention: apparent altaz differs by aberration only.
            app_alt, app_az, _ = ast.apparent().altaz()
            worst_aberr = max(worst_aberr, abs(app_alt.degrees - alt.degrees))
            d_az = (app_az.degrees - az.degrees + 180.0) % 360.0 - 180.0
            worst_aberr = max(worst_aberr, abs(d_az) * np.cos(alt.radians))
        geo = earth.at(t).observe(mars)
        sub = wgs84.subpoint_of(geo)
        row += [
            "%.6f" % sub.latitude.degrees,
            "%.6f" % sub.longitude.degrees,
            "%.6f" % (geo.light_time * 86400.0),
        ]
        el_n, el_r, az_m, tau_m = earth_from_insight(ts, earth, mars, t)
        row += ["%.6f" % el_n, "%.6f" % el_r, "%.6f" % az_m, "%.6f" % tau_m]
        rows.append(",".join(row))
    if worst_aberr > 0.01:
        sys.exit("apparent vs astrometric altaz differ by %.4f deg: convention mix-up" % worst_aberr)

    header = [
        "# DTE geometry reference from JPL DE421 for crates/linkbudget/tests/dte_de421.rs.",
        "# Made by scripts/dte/make_reference.py with skyfield %s, skyfield-data %s (de421.bsp),"
        % (skyfield.__version__, "7.0.0")
        + " numpy %s, Python %d.%d." % ((np.__version__,) + tuple(sys.version_info[:2])),
        "# Time: utc as given; tdb_jd = skyfield's TDB Julian date. Earth orientation and UT1:"
        " skyfield (IAU 2000A nutation, IAU 2006 precession, bundled IERS UT1; no polar motion).",
        "# Stations (WGS84 geodetic, height above ellipsoid): green_bank 38.4331 N 79.8398 W 824 m;"
        " effelsberg 50.5248 N 6.8836 E 417 m.",
        "# *_mars_el_deg/_az_deg: astrometric Mars (light time, no aberration, no deflection,"
        " no refraction) above the geodetic horizon; az from north through east.",
        "# gb_light_time_s: one-way light time Mars -> Green Bank (Mars at t - tau).",
        "# submars_lat_deg/lon_deg: wgs84.subpoint_of(geocentric astrometric Mars): geodetic"
        " point whose ellipsoid normal passes through Mars; lon east, (-180, 180].",
        "# geo_light_time_s: one-way light time Mars -> geocentre.",
        "# insight_earth_el_deg: Earth (at t - tau) from InSight 4.502 N 135.623 E planetocentric"
        " on the 3396.19/3376.20 km Mars ellipsoid at t, above the ellipsoid-normal horizon;",
        "#   insight_earth_el_radial_deg: same with the radial vertical; insight_earth_az_deg from"
        " Mars north through east; insight_light_time_s: tau. Mars frame: IAU 2015 (pck00011).",
        "# Epochs: 2018-11-26 19:30..20:00 UTC every minute; 2018-05-05..2018-06-08 at 19:40 UTC.",
        "utc,tdb_jd,gb_mars_el_deg,gb_mars_az_deg,gb_light_time_s,ef_mars_el_deg,ef_mars_az_deg,"
        "submars_lat_deg,submars_lon_deg,geo_light_time_s,insight_earth_el_deg,"
        "insight_earth_el_radial_deg,insight_earth_az_deg,insight_light_time_s",
    ]
    with open(out, "w") as f:
        f.write("\n".join(header + rows) + "\n")
    print("wrote %s (%d epochs; astrometric vs apparent altaz within %.4f deg)" % (out, len(rows), worst_aberr))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Write DE421 reference states of the Earth and Mars for the VSOP87 validation test.

Truth source: JPL DE421 (Folkner, Williams & Boggs 2009, IPN Progress Report 42-178) as shipped
by the PyPI package ``de421`` (Chebyshev coefficients of the JPL export format) and evaluated
with ``jplephem.ephem.Ephemeris`` (pinned versions: requirements.txt). No file is downloaded:
the ephemeris is inside the ``de421`` package.

Bodies (all heliocentric = body wrt SSB minus Sun wrt SSB, ICRF axes, DE421's own frame):

* Earth = the planet itself, i.e. the SPK chain 0->3 (Earth-Moon barycentre, EMB) plus 3->399.
  The JPL export format stores the EMB wrt SSB and the geocentric Moon g = Moon - Earth, so
  Earth = EMB - g / (1 + EMRAT), with DE421's EMRAT = 81.3005690699153.
* Mars = DE421 body 4, the Mars *system* barycentre (0->4). The offset of the planet's centre
  from it (Phobos and Deimos) is well under 1 m, far below the 150 km tolerance tested.

Epochs (TDB Julian dates, deterministic): JD 2451545.0 + 270.375 k for k = 0..41
(2000-01-01 to 2030-05), plus the Phoenix 2007 launch (2007-08-04 09:26:34 UTC ~ JD TDB
2454316.894) and Mars arrival (2008-05-25 23:38 UTC ~ JD TDB 2454612.486) epochs.

Output: crates/dynamics/tests/data/de421_earth_mars.csv with columns
``jd_tdb,body,x_km,y_km,z_km,vx_km_s,vy_km_s,vz_km_s`` (repr() precision, i.e. round-trip
exact doubles), preceded by ``#`` comment lines saying how it was made.

Usage:
    python3 -m venv /tmp/de421-venv
    /tmp/de421-venv/bin/pip install -r scripts/de421/requirements.txt
    /tmp/de421-venv/bin/python scripts/de421/make_reference.py
"""

import os
import sys

import de421
import jplephem
import numpy as np
from jplephem.ephem import Ephemeris

SECONDS_PER_DAY = 86400.0

EPOCHS_JD_TDB = [2451545.0 + 270.375 * k for k in range(42)] + [2454316.894, 2454612.486]


def state(eph, name, jd):
    """Position (km) and velocity (km/day) of `name` wrt the SSB as two 3-vectors."""
    pos, vel = eph.position_and_velocity(name, jd)
    return np.asarray(pos, dtype=float).reshape(3), np.asarray(vel, dtype=float).reshape(3)


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = os.path.join(root, "crates", "dynamics", "tests", "data", "de421_earth_mars.csv")
    eph = Ephemeris(de421)
    earth_share = 1.0 / (1.0 + eph.EMRAT)

    lines = [
        "# DE421 heliocentric ICRF states of the Earth (planet) and Mars (system barycentre).",
        "# Made by scripts/de421/make_reference.py with jplephem %s, de421 %s, numpy %s."
        % (jplephem.__version__, "2008.1", np.__version__),
        "# Heliocentric = body wrt SSB - Sun wrt SSB. Earth = EMB - Moon_geocentric/(1+EMRAT),"
        " EMRAT = %r." % float(eph.EMRAT),
        "# Mars = DE421 body 4 (Mars system barycentre; planet offset < 1 m).",
        "# Time: TDB Julian date. Units: km and km/s (km/day from DE421 divided by 86400).",
        "jd_tdb,body,x_km,y_km,z_km,vx_km_s,vy_km_s,vz_km_s",
    ]
    for jd in EPOCHS_JD_TDB:
        sun_r, sun_v = state(eph, "sun", jd)
        emb_r, emb_v = state(eph, "earthmoon", jd)
        moon_r, moon_v = state(eph, "moon", jd)  # geocentric in the JPL export format
        mars_r, mars_v = state(eph, "mars", jd)
        earth_r = emb_r - moon_r * earth_share - sun_r
        earth_v = emb_v - moon_v * earth_share - sun_v
        for body, r, v in (("earth", earth_r, earth_v), ("mars", mars_r - sun_r, mars_v - sun_v)):
            v = v / SECONDS_PER_DAY
            lines.append(
                ",".join([repr(float(jd)), body] + [repr(float(c)) for c in list(r) + list(v)])
            )
    with open(out, "w", encoding="ascii") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote %s (%d epochs)" % (out, len(EPOCHS_JD_TDB)), file=sys.stderr)


if __name__ == "__main__":
    main()

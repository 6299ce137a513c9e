"""The building blocks: embedded scenarios, the atmosphere density, one probe flight and the
link equation. Each calls the function the analysis itself calls, on a scenario loaded as the
CLI loads it (defaults, then the file or embedded scenario, then ``set`` overrides)."""

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _native
from ._values import overrides

PathLike = Union[str, "os.PathLike[str]"]


def scenarios() -> List[Dict[str, Any]]:
    """The embedded scenarios: ``{"name", "command", "default", "summary"}`` each."""
    return [
        {"name": n, "command": c, "default": d, "summary": s}
        for n, c, d, s in _native.scenarios()
    ]


def scenario_toml(name: str) -> str:
    """The TOML text of the embedded scenario ``name`` (``marsnet scenarios show NAME``)."""
    return _native.scenario_text(name)


def scenario(
    name: Optional[str] = None,
    config: Optional[PathLike] = None,
    command: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """The fully resolved scenario as a dict: every key, with the defaults filled in, the
    values of the embedded scenario ``name`` or of the file ``config`` (give its ``command``:
    ``"target"``, ``"tcm"`` or ``"link"``) and the ``set`` overrides applied; the dict of the
    config.toml a run of it writes.

    Raises:
        ScenarioError: an unknown name, a bad file or override (naming key and line).
    """
    js, _ = _native.scenario_resolved(
        command=command,
        scenario=name,
        config=None if config is None else os.fspath(config),
        sets=overrides(set),
    )
    return json.loads(js)


def _scalar_or_array(x):
    a = np.asarray(x, dtype=float)
    return a, a.ndim == 0


def density(
    altitude_m,
    scenario: Optional[str] = None,
    config: Optional[PathLike] = None,
    set: Optional[Mapping[str, Any]] = None,
):
    """Atmosphere density, kg/m³, at geometric altitude(s) ``altitude_m`` (m above the
    reference sphere), of the ``[atmosphere]`` a ``target`` scenario flies through (default
    cerberus-network: the Mars-GRAM 2010 nominal table, log-linear between its 500 m nodes).

    Returns a float for a scalar altitude, a NumPy array of the same shape otherwise.
    """
    a, scalar = _scalar_or_array(altitude_m)
    rho = np.asarray(
        _native.density(
            a.ravel().tolist(),
            scenario=scenario,
            config=None if config is None else os.fspath(config),
            sets=overrides(set),
        ),
        dtype=float,
    ).reshape(a.shape)
    return float(rho) if scalar else rho


def fly_probe(
    entry: Optional[Mapping[str, float]] = None,
    beta_kg_m2: Optional[float] = None,
    scenario: Optional[str] = None,
    config: Optional[PathLike] = None,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """Fly one probe of a ``target`` scenario from its entry state to the surface, as
    ``marsnet target design`` flies its central trajectory (same equations of motion,
    atmosphere and design tolerances).

    Args:
        entry: entry-interface values replacing the scenario's ``[entry]`` keys:
            ``altitude_m``, ``lat_deg``, ``lon_deg``, ``speed_m_s`` (planet-relative),
            ``fpa_deg``, ``heading_deg``.
        beta_kg_m2: the probe's ballistic coefficient (``probe.beta_kg_m2``).
        scenario, config, set: the scenario, as for :func:`marsnet.run`.

    Returns:
        A dict: ``landed``; when landed ``impact_s``, ``lat_deg``, ``lon_deg``,
        ``ground_track_deg``, ``skips`` and ``loads`` (peak deceleration, dynamic pressure,
        heat rate and their times, heat load); else ``periapsis_altitude_m``. And
        ``trajectory``: NumPy arrays ``t_s``, ``altitude_m``, ``speed_m_s``, ``fpa_deg``,
        ``lat_deg``, ``lon_deg`` at the entry state and every accepted integration step.
    """
    sets = dict(set or {})
    for key, value in (entry or {}).items():
        sets[f"entry.{key}"] = value
    if beta_kg_m2 is not None:
        sets["probe.beta_kg_m2"] = beta_kg_m2
    js, samples = _native.fly_probe(
        scenario=scenario,
        config=None if config is None else os.fspath(config),
        sets=overrides(sets),
    )
    out = json.loads(js)
    a = np.asarray(samples, dtype=float).reshape(-1, 6)
    names = ("t_s", "altitude_m", "speed_m_s", "fpa_deg", "lat_deg", "lon_deg")
    out["trajectory"] = {n: a[:, i].copy() for i, n in enumerate(names)}
    return out


_TERMS = (
    "range_m",
    "frequency_hz",
    "tx_power_dbm",
    "g_tx_dbic",
    "l_tx_db",
    "eirp_dbm",
    "g_rx_dbic",
    "l_rx_db",
    "free_space_loss_db",
    "polarization_loss_db",
    "other_loss_db",
    "plasma_loss_db",
    "rx_dbm",
    "threshold_dbm",
    "margin_db",
)


def link_budget(range_m, g_tx_dbic, g_rx_dbic, t_since_entry_s=0.0, **params) -> Dict[str, Any]:
    """The link equation, term by term: ``EIRP = P_tx + G_tx − L_tx``,
    ``P_rx = EIRP + G_rx − L_rx − L_fs − L_pol − L_other − L_plasma`` with the free-space loss
    ``L_fs = 20 log10(4π d f / c)``, and ``margin = P_rx − threshold``.

    Args:
        range_m, g_tx_dbic, g_rx_dbic, t_since_entry_s: scalars or arrays (broadcast together);
            the time since entry selects the plasma term.
        **params: the link parameters, as in a link scenario's ``[transmitter]`` and receiver
            tables: ``frequency_hz``, ``tx_power_dbm``, ``tx_circuit_loss_db``,
            ``rx_circuit_loss_db``, ``polarization_loss_db``, ``other_loss_db``,
            ``threshold_dbm``, ``plasma`` (``{"start_s", "end_s", "attenuation_db"}`` or
            ``None``); any left out take the InSight stand-in defaults.

    Returns:
        A dict of every term (``eirp_dbm``, ``free_space_loss_db``, ``rx_dbm``,
        ``margin_db``, ...): floats for scalar inputs, NumPy arrays otherwise.
    """
    arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in
                                   (range_m, g_tx_dbic, g_rx_dbic, t_since_entry_s)))
    shape = arrays[0].shape
    flat = [a.ravel().tolist() for a in arrays]
    terms = json.loads(_native.link_budget(*flat, json.dumps(params)))
    out = {}
    for name in _TERMS:
        col = np.asarray([t[name] for t in terms], dtype=float).reshape(shape)
        out[name] = float(col) if col.ndim == 0 else col
    return out

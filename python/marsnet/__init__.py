"""marsnet from Python: run any analysis as the command line does, and script with its
building blocks.

>>> import marsnet
>>> run = marsnet.run("tcm mc", trials=500, seed=1)
>>> run.results["total_dv_m_s"]["p99"]

Commands: ``target sweep|design|mc``, ``tcm design|mc|budget``, ``link design|mc``. A run writes the
CLI's folder (summary.json, CSV tables, run.mcap, plots); :class:`Run` reads it back.
"""

from ._native import AnalysisError, ScenarioError, __version__
from ._blocks import density, fly_probe, link_budget, scenario, scenario_toml, scenarios
from ._run import COMMANDS, Run, run

__all__ = [
    "AnalysisError",
    "COMMANDS",
    "Run",
    "ScenarioError",
    "__version__",
    "density",
    "fly_probe",
    "link_budget",
    "run",
    "scenario",
    "scenario_toml",
    "scenarios",
]

"""``marsnet.run``: one run of an analysis, as the CLI makes it, and what it wrote."""

import csv
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Union

from . import _native
from ._values import overrides

COMMANDS = [name for name, _ in _native.commands()]


class Run:
    """A committed run: its folder and what it holds.

    Attributes:
        dir: the output folder (``pathlib.Path``).
        summary: summary.json as a dict (header and ``results``).
        results: ``summary["results"]``, the typed results of the analysis.
        report: the text report the CLI prints on stdout.
        files: every file of the folder, relative paths, sorted (plots under ``plots/``).
    """

    def __init__(self, command: str, folder: str, report: str, tmp=None):
        self.command = command
        self.dir = Path(folder)
        self.report = report
        self._tmp = tmp  # a TemporaryDirectory kept for as long as the Run lives
        with open(self.dir / "summary.json", encoding="utf-8") as f:
            self.summary: Dict[str, Any] = json.load(f)
        self.results: Dict[str, Any] = self.summary["results"]
        self.files: List[str] = sorted(
            str(p.relative_to(self.dir)).replace(os.sep, "/")
            for p in self.dir.rglob("*")
            if p.is_file()
        )

    @property
    def tables(self) -> List[str]:
        """The names of the CSV tables (``"cases"`` for cases.csv), sorted."""
        return [f[: -len(".csv")] for f in self.files if f.endswith(".csv") and "/" not in f]

    def table(self, name: str):
        """The CSV table ``name`` (``"cases"`` or ``"cases.csv"``): a pandas DataFrame when
        pandas is installed, a list of dicts otherwise (numbers as floats, an empty cell as
        NaN, text as str)."""
        file = name if name.endswith(".csv") else name + ".csv"
        path = self.dir / file
        if file not in self.files:
            raise KeyError(
                f"{self.command} wrote no {file}; its tables are {', '.join(self.tables) or 'none'}"
            )
        try:
            import pandas
        except ImportError:
            return _read_csv(path)
        return pandas.read_csv(path)

    def __repr__(self) -> str:
        return f"Run({self.command!r}, dir={str(self.dir)!r}, {len(self.files)} files)"


def _cell(text: str) -> Union[float, str]:
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return text


def _read_csv(path: Path) -> List[Dict[str, Union[float, str]]]:
    with open(path, newline="", encoding="utf-8") as f:
        return [{k: _cell(v) for k, v in row.items()} for row in csv.DictReader(f)]


def run(
    command: str,
    scenario: Optional[str] = None,
    config: Optional[Union[str, os.PathLike]] = None,
    set: Optional[Mapping[str, Any]] = None,
    trials: Optional[int] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    out: Optional[Union[str, os.PathLike]] = None,
    force: bool = False,
    quiet: bool = False,
) -> Run:
    """Run a marsnet analysis, exactly as the command line does, and return its :class:`Run`.

    Args:
        command: ``"target sweep"``, ``"target design"``, ``"target mc"``, ``"tcm design"``,
            ``"tcm mc"``, ``"tcm budget"``, ``"link design"`` or ``"link mc"``.
        scenario: an embedded scenario by name (``--scenario``), e.g. ``"phoenix-close"``.
        config: a scenario file (``--config``).
        set: scenario overrides (``--set``), e.g. ``{"probe.beta_kg_m2": 12}``.
        trials: the Monte Carlo size (``--trials``, ``--samples`` or ``--cases``).
        seed: the random seed (``--seed``).
        threads: worker threads for this run (default: all cores).
        out: the output folder (``--out``); ``None`` runs in a temporary folder kept for as
            long as the returned ``Run`` lives.
        force: replace a non-empty ``out`` that marsnet wrote (``--force``).
        quiet: no notes or progress bars on stderr (``--quiet``).

    Raises:
        ScenarioError: a bad scenario, override, flag or output folder (the CLI's exit 2).
        AnalysisError: the analysis could not complete (exit 1).
        KeyboardInterrupt: Ctrl-C; the run stops after the trial in progress and writes nothing.
    """
    for flag, value in (("trials", trials), ("seed", seed), ("threads", threads)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < 0):
            raise _native.ScenarioError(f"{flag} = {value!r}: must be a whole number >= 0")
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="marsnet-")
        out = os.path.join(tmp.name, "run")
    folder, report = _native.run(
        command,
        out=os.fspath(out),
        scenario=scenario,
        config=None if config is None else os.fspath(config),
        sets=overrides(set),
        trials=trials,
        seed=seed,
        threads=threads,
        force=force,
        quiet=quiet,
    )
    return Run(command, folder, report, tmp)

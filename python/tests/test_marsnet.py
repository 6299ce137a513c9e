"""The installed `marsnet` wheel against the `marsnet` command: runs, errors, tables and the
building blocks. Run by .ci/run on a wheel built and installed into a fresh venv:

    pip install .  &&  pytest python/tests

The command is the wheel's own `marsnet` (the same program as the Rust binary); with
MARSNET_BIN set, runs are also compared with that binary.
"""

import math
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import marsnet

REPO = Path(__file__).resolve().parents[2]
# The wheel's `marsnet` command, beside this interpreter (a venv's bin/ need not be on PATH).
WHEEL_CLI = shutil.which("marsnet", path=str(Path(sys.executable).parent)) or shutil.which("marsnet")
try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

# Every command at a size that runs in about a second.
SIZES = {
    "target sweep": {},
    "target design": {},
    "target mc": {"trials": 24},
    "tcm design": {},
    "tcm mc": {"trials": 300},
    "tcm budget": {},
    "link design": {},
    "link mc": {"trials": 12},
}
FLAG = {"target mc": "--trials", "tcm mc": "--samples", "link mc": "--cases"}


def clis():
    """The command lines to compare with: the wheel's `marsnet`, and MARSNET_BIN if set."""
    found = [WHEEL_CLI or pytest.fail("the wheel installs a `marsnet` command")]
    if os.environ.get("MARSNET_BIN"):
        found.append(os.environ["MARSNET_BIN"])
    return found


def cli_run(exe, command, out, size, seed=None):
    args = [exe, "-q", *command.split(), "--out", str(out)]
    if "trials" in size:
        args += [FLAG[command], str(size["trials"])]
    if seed is not None:
        args += ["--seed", str(seed)]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def read_json(path):
    import json

    with open(path, encoding="utf-8") as f:
        return json.load(f)


def same_numbers(a, b, path="results"):
    """a == b, NaN equal to NaN (summary.json writes no NaN, but be exact about it)."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            same_numbers(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same_numbers(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


@pytest.mark.parametrize("command", marsnet.COMMANDS)
def test_run_gives_the_cli_results_and_files(command, tmp_path):
    size = SIZES[command]
    seed = 11 if "trials" in size else None
    run = marsnet.run(command, trials=size.get("trials"), seed=seed, quiet=True)
    assert run.summary["command"] == command
    for i, exe in enumerate(clis()):
        out = tmp_path / f"cli{i}"
        cli_run(exe, command, out, size, seed)
        same_numbers(run.results, read_json(out / "summary.json")["results"])
        cli_files = sorted(
            str(p.relative_to(out)).replace(os.sep, "/") for p in out.rglob("*") if p.is_file()
        )
        assert run.files == cli_files
        for name in run.files:
            if name.endswith((".csv", ".f32")) or name == "config.toml":
                assert (run.dir / name).read_bytes() == (out / name).read_bytes(), name
    print(f"{command}: results and {len(run.files)} files as the CLI's")


def test_readme_example_tcm_mc_p99():
    """The README's one-liner, as a user types it (a fresh process, the default run)."""
    p = subprocess.run(
        [
            sys.executable,
            "-c",
            "import marsnet; print(marsnet.run('tcm mc').results['total_dv_m_s']['p99'])",
        ],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stderr
    p99 = float(p.stdout)
    assert 20.0 < p99 < 100.0, p99


def test_run_out_folder_and_force(tmp_path):
    out = tmp_path / "design"
    run = marsnet.run("target design", out=out, quiet=True)
    assert run.dir == out and (out / "summary.json").exists()
    with pytest.raises(marsnet.ScenarioError, match="force"):
        marsnet.run("target design", out=out, quiet=True)
    marsnet.run("target design", out=out, force=True, quiet=True)
    # A temporary run's folder lives as long as its Run.
    tmp = marsnet.run("target sweep", quiet=True)
    folder = tmp.dir
    assert folder.exists()
    del tmp
    import gc

    gc.collect()
    assert not folder.exists()


def cli_error(args):
    p = subprocess.run([WHEEL_CLI, "-q", *args], capture_output=True, text=True)
    return p.returncode, p.stderr.strip()


def test_bad_key_raises_scenario_error_naming_the_key_with_the_cli_message(tmp_path):
    with pytest.raises(marsnet.ScenarioError) as e:
        marsnet.run("tcm mc", set={"mc.sampels": 10}, out=tmp_path / "x", quiet=True)
    assert "mc.sampels" in str(e.value)
    assert not (tmp_path / "x").exists()
    code, err = cli_error(["tcm", "mc", "--set", "mc.sampels=10", "--out", str(tmp_path / "y")])
    assert code == 2
    assert err == f"error: {e.value}"
    # An analysis key of the wrong type, a bad value, a file error: the same message.
    for kwargs, args in [
        ({"set": {"probe.beta_kg_m2": -3}}, ["--set", "probe.beta_kg_m2=-3"]),
        ({"scenario": "phoenix-open"}, ["--scenario", "phoenix-open"]),
        ({"config": tmp_path / "missing.toml"}, ["--config", str(tmp_path / "missing.toml")]),
    ]:
        with pytest.raises(marsnet.ScenarioError) as e:
            marsnet.run("target design", out=tmp_path / "z", quiet=True, **kwargs)
        code, err = cli_error(["target", "design", *args, "--out", str(tmp_path / "z")])
        assert code == 2 and err == f"error: {e.value}", (kwargs, err)
    with pytest.raises(marsnet.ScenarioError, match="unknown command"):
        marsnet.run("target flyby")
    with pytest.raises(marsnet.ScenarioError, match="has no trials"):
        marsnet.run("tcm design", trials=5)
    with pytest.raises(marsnet.ScenarioError, match="threads"):
        marsnet.run("tcm design", threads=0)


def test_table_reads_every_csv(monkeypatch):
    runs = [marsnet.run(c, trials=SIZES[c].get("trials"), quiet=True) for c in marsnet.COMMANDS]
    n = 0
    for run in runs:
        assert run.tables, run.command
        for name in run.tables:
            header = (run.dir / f"{name}.csv").read_text(encoding="utf-8").splitlines()[0]
            columns = header.split(",")
            lines = len((run.dir / f"{name}.csv").read_text(encoding="utf-8").splitlines())
            df = run.table(name)
            try:
                import pandas  # noqa: F401

                assert list(df.columns) == columns and len(df) == lines - 1, name
            except ImportError:
                assert list(df[0]) == columns and len(df) == lines - 1, name
            n += 1
        with pytest.raises(KeyError, match="wrote no"):
            run.table("no-such-table")
    # Without pandas: a list of dicts, numbers as floats, empty cells NaN.
    monkeypatch.setitem(sys.modules, "pandas", None)
    rows = runs[marsnet.COMMANDS.index("link design")].table("links.csv")
    assert isinstance(rows, list) and isinstance(rows[0], dict)
    assert isinstance(rows[0]["range_km"], float) and rows[0]["asset"] == "MRO"
    assert all(math.isnan(r["station_mars_elevation_deg"]) for r in rows if r["asset"] == "MRO")
    print(f"{n} tables read")


def test_scenario_is_the_config_a_run_writes():
    if tomllib is None:
        pytest.skip("tomllib needs Python 3.11")
    names = [s["name"] for s in marsnet.scenarios()]
    assert set(names) >= {"cerberus-network", "phoenix-open", "insight-2018"}
    for s in marsnet.scenarios():
        command = {"target": "target design", "tcm": "tcm design", "link": "link design"}
        run = marsnet.run(command[s["command"]], scenario=s["name"], quiet=True)
        with open(run.dir / "config.toml", "rb") as f:
            written = tomllib.load(f)
        assert marsnet.scenario(s["name"]) == written, s["name"]
        assert marsnet.scenario_toml(s["name"]).startswith("#")
    got = marsnet.scenario("phoenix-open", set={"mc.samples": 77})
    assert got["mc"]["samples"] == 77
    with pytest.raises(marsnet.ScenarioError, match="no-such"):
        marsnet.scenario("no-such")


def test_fly_probe_is_the_cli_central_trajectory():
    design = marsnet.run("target design", quiet=True).results["central_site"]
    f = marsnet.fly_probe()
    assert f["landed"]
    for key in ("lat_deg", "lon_deg", "impact_s"):
        print(f"{key}: CLI {design[key]!r}, Python {f[key]!r}")
        assert f[key] == design[key], key
    for key, value in f["loads"].items():
        assert value == design[key], key
    tr = f["trajectory"]
    assert tr["altitude_m"][0] == pytest.approx(125e3, abs=1e-6)
    assert tr["t_s"][-1] == pytest.approx(f["impact_s"], abs=1e-6)
    assert abs(tr["altitude_m"][-1]) < 1e-3
    # The entry override: a steeper entry lands sooner, a set= beta too.
    steep = marsnet.fly_probe(entry={"fpa_deg": -14.0})
    assert steep["impact_s"] < f["impact_s"]
    heavy = marsnet.run("target design", set={"probe.beta_kg_m2": 20.0}, quiet=True)
    assert marsnet.fly_probe(beta_kg_m2=20.0)["impact_s"] == heavy.results["central_site"]["impact_s"]


def test_density_is_the_cli_table():
    """Nodes of the atmosphere table the CLI embeds (configs/atmospheres) exactly; between two
    nodes the log-linear (geometric-mean) value."""
    rows = (REPO / "configs/atmospheres/marsgram2010-nominal.csv").read_text().splitlines()
    data = [r for r in rows if r and not r.startswith("#")][1:]
    nodes = [(float(a), float(d)) for a, d, *_ in (r.split(",") for r in data)]
    import numpy as np

    h = np.array([a for a, _ in nodes])
    rho = marsnet.density(h)
    assert isinstance(rho, np.ndarray) and rho.shape == h.shape
    assert list(rho) == [d for _, d in nodes]
    (h0, d0), (h1, d1) = nodes[100], nodes[101]
    mid = marsnet.density(0.5 * (h0 + h1))
    assert isinstance(mid, float)
    assert mid == pytest.approx(math.sqrt(d0 * d1), rel=1e-12)
    assert marsnet.density(250e3) == 0.0  # above the table: zero (the scenario's `above`)


def test_link_budget_is_the_cli_link_equation():
    run = marsnet.run("link design", quiet=True)
    sc = marsnet.scenario("insight-2018")
    tx = sc["transmitter"]
    receivers = {a["name"]: a["receiver"] for k in ("orbiter", "flyby", "station") for a in sc[k]}
    rows = run.table("links")
    try:
        rows = rows.to_dict("records")
    except AttributeError:
        pass
    worst = 0.0
    for asset, rx in receivers.items():
        mine = [r for r in rows if r["asset"] == asset]
        assert mine, asset
        params = {
            "frequency_hz": tx["frequency_hz"],
            "tx_power_dbm": tx["tx_power_dbm"],
            "tx_circuit_loss_db": tx["tx_circuit_loss_db"],
            "plasma": tx["plasma"],
            **{k: rx[k] for k in ("rx_circuit_loss_db", "polarization_loss_db", "other_loss_db", "threshold_dbm")},
        }
        import numpy as np

        terms = marsnet.link_budget(
            np.array([r["range_km"] for r in mine]) * 1e3,
            [r["g_tx_dbic"] for r in mine],
            [r["g_rx_dbic"] for r in mine],
            [r["t_since_entry_s"] for r in mine],
            **params,
        )
        for name, column in (
            ("eirp_dbm", "eirp_dbm"),
            ("free_space_loss_db", "free_space_loss_db"),
            ("plasma_loss_db", "plasma_loss_db"),
            ("rx_dbm", "link_equation_rx_dbm"),
        ):
            err = np.max(np.abs(terms[name] - np.array([r[column] for r in mine])))
            worst = max(worst, err)
            assert err < 1e-9, (asset, name, err)
    print(f"link equation vs links.csv: worst |difference| {worst:.2e} dB")
    scalar = marsnet.link_budget(1.0e6, 0.0, 0.0)
    assert isinstance(scalar["margin_db"], float)
    assert scalar["margin_db"] == pytest.approx(scalar["rx_dbm"] - scalar["threshold_dbm"])
    with pytest.raises(marsnet.ScenarioError, match="tx_powr_dbm"):
        marsnet.link_budget(1e6, 0, 0, tx_powr_dbm=40)


def test_run_releases_the_gil():
    done = []
    worker = threading.Thread(
        target=lambda: done.append(marsnet.run("link mc", trials=40, quiet=True))
    )
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert done and ticks > 50, ticks


def test_ctrl_c_stops_a_run_and_leaves_nothing(tmp_path):
    out = tmp_path / "mc"
    code = (
        "import marsnet, sys\n"
        "try:\n"
        f"    marsnet.run('target mc', trials=200000, out={str(out)!r})\n"
        "except KeyboardInterrupt as e:\n"
        "    print('interrupted:', e); sys.exit(130)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    # Wait for the run to start (its staging folder appears), then Ctrl-C.
    deadline = time.time() + 60
    while time.time() < deadline and not any(tmp_path.iterdir()):
        time.sleep(0.05)
    time.sleep(0.5)
    started = time.time()
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    print(f"stopped {time.time() - started:.2f} s after Ctrl-C: {stdout.strip()}")
    assert p.returncode == 130, stderr
    assert "interrupted" in stdout
    assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())


def test_the_wheels_command_is_the_cli():
    exe = WHEEL_CLI
    v = subprocess.run([exe, "--version"], capture_output=True, text=True)
    assert v.returncode == 0 and v.stdout.strip() == f"marsnet {marsnet.__version__}"
    c = subprocess.run([exe, "completions", "bash"], capture_output=True, text=True)
    assert c.returncode == 0 and "tcm" in c.stdout
    bad = subprocess.run([exe, "tcm", "mc", "--samples", "x"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--samples" in bad.stderr


def test_readme_python_example_runs(tmp_path, monkeypatch):
    """The README's Python example (the block after "## Python" that imports matplotlib), run
    as written in an empty folder: it writes its histogram."""
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    text = (REPO / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Python") :]
    block = section[section.index("```python") + len("```python") : section.index("```\n", section.index("```python") + 3)]
    assert "import matplotlib" in block and len(block.strip().splitlines()) <= 12, block
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {})
    png = tmp_path / "phoenix_open_total_dv.png"
    assert png.exists() and png.stat().st_size > 10_000


def test_run_trade_from_a_study_file_as_the_cli(tmp_path):
    """A trade study file through `marsnet.run("trade", config=...)`, against the CLI's."""
    study = REPO / "configs/studies/phoenix-open-tcm1-delay.toml"
    run = marsnet.run("trade", config=study, trials=100, quiet=True)
    points = run.results["points"]
    assert [p["values"]["tcm[TCM-1].time"] for p in points] == [
        "L+5d", "L+10d", "L+15d", "L+20d", "L+25d", "L+30d"
    ]
    table = run.table("trade")
    assert len(table) == 6
    out = tmp_path / "cli"
    p = subprocess.run(
        [WHEEL_CLI, "-q", "trade", "--config", str(study), "--trials", "100",
         "--out", str(out)],
        capture_output=True, text=True,
    )
    assert p.returncode == 0, p.stderr
    same_numbers(run.results, read_json(out / "summary.json")["results"])

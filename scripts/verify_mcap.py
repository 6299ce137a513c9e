#!/usr/bin/env python3
"""Independent verification of marsnet's run.mcap files with the reference MCAP readers.

Usage: verify_mcap.py OUTDIR [OUTDIR ...]

Each OUTDIR is a marsnet output directory (summary.json, config.toml, run.mcap, and for
`target mc` trials.csv). Uses the PyPI packages `mcap` and `mcap-protobuf-support` (pinned in
scripts/requirements-ci.txt; .ci/run installs them into a virtual environment) — not marsnet's
code — to check:

* CRCs (chunks, data and summary sections, attachments) while reading every record;
* the header (library marsnet/<version>), the `marsnet.run` metadata record against
  summary.json, and the config.toml attachment against the file beside it;
* the summary statistics: message counts per channel equal to the messages read, and for
  `target mc` equal to trials x probes (/target/landing_site) and trials (/target/trial);
* `tcm design`: the /tcm/scene nominal and one marker per TCM with its epoch from summary.json;
* `tcm mc`: /tcm/sample and every /tcm/bplane/<tcm> against samples.csv, exactly;
* `link mc`: /link/case vs cases.csv, traces vs traces.csv, Table 3 link metrics vs numpy;
* `link design`: /link/scene entities and every /link/<asset>/margin against links.csv,
  exactly, and the link equation re-added from links.csv and config.toml;
* every message decoded with its protobuf schema, log_time non-decreasing and equal to
  publish_time;
* decoded values against summary.json and trials.csv (`target mc`): each trial's record and
  each probe's landing site, exactly (the same shortest-round-trip decimal text).

Exits non-zero with a message on the first mismatch; prints one line per file when it passes.
"""
import csv
import json
import math
import sys
from collections import Counter
from pathlib import Path

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def fail(msg: str) -> None:
    sys.exit(f"verify_mcap: FAIL: {msg}")


def same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


def num(s: str) -> float:
    """A CSV cell as a number; an empty cell is NaN."""
    return float(s) if s != "" else float("nan")


def read_rows(d: Path, name: str, expected: int) -> list:
    """The rows of the CSV table d/name, which must number `expected` (summary.json's count)."""
    rows = list(csv.DictReader(open(d / name)))
    if len(rows) != expected:
        fail(f"{d}/{name} has {len(rows)} rows, summary says {expected}")
    return rows


def one_per_row(path: Path, decoded: dict, topic: str, rows: list, what: str) -> list:
    """The (log_time, message) pairs on `topic`, which must be one per row of `rows` (`what`)."""
    msgs = decoded.get(topic, [])
    if len(msgs) != len(rows):
        fail(f"{path}: {len(msgs)} {topic} messages for {len(rows)} {what}")
    return msgs


def check_dir(d: Path) -> str:
    summary = json.loads((d / "summary.json").read_text())
    config = (d / "config.toml").read_bytes()
    path = d / "run.mcap"
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        if not header.library.startswith("marsnet/"):
            fail(f"{path}: header library {header.library!r}")
        if header.library != f"marsnet/{summary['marsnet_version']}":
            fail(f"{path}: header library {header.library!r} vs version {summary['marsnet_version']}")
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        run = meta.get("marsnet.run")
        if run is None:
            fail(f"{path}: no marsnet.run metadata")
        expected_seed = "null" if summary["seed"] is None else str(summary["seed"])
        for key, want in [("command", summary["command"]), ("seed", expected_seed),
                          ("config_sha256", summary["config_sha256"]),
                          ("version", summary["marsnet_version"])]:
            if run.get(key) != want:
                fail(f"{path}: marsnet.run {key} = {run.get(key)!r}, summary.json says {want!r}")
        atts = {a.name: a for a in reader.iter_attachments()}
        if "config.toml" not in atts or atts["config.toml"].data != config:
            fail(f"{path}: config.toml attachment differs from {d / 'config.toml'}")
        stats = reader.get_summary().statistics
        channels = reader.get_summary().channels
        counts = Counter()
        last = -1
        decoded = {"/target/landing_site": [], "/target/trial": [], "/target/scene": [], "/log": []}
        for schema, channel, message, proto in reader.iter_decoded_messages():
            counts[channel.topic] += 1
            if message.log_time < last:
                fail(f"{path}: log_time decreases at {channel.topic}")
            if message.publish_time != message.log_time:
                fail(f"{path}: publish_time != log_time on {channel.topic}")
            last = message.log_time
            decoded.setdefault(channel.topic, []).append((message.log_time, proto))
    for cid, n in stats.channel_message_counts.items():
        topic = channels[cid].topic
        if counts[topic] != n:
            fail(f"{path}: summary says {n} messages on {topic}, read {counts[topic]}")
    if stats.message_count != sum(counts.values()):
        fail(f"{path}: summary message_count {stats.message_count} vs {sum(counts.values())} read")
    if summary["command"].startswith("target"):
        scene = decoded["/target/scene"]
        if len(scene) != 1 or not any(e.id == "mars" for e in scene[0][1].entities):
            fail(f"{path}: expected one scene update with a Mars entity")
    if summary["command"] == "target mc":
        check_mc(d, path, summary, decoded)
    if summary["command"] == "tcm design":
        check_tcm_scene(path, summary, decoded)
    if summary["command"] == "tcm mc":
        check_tcm_mc(d, path, summary, decoded)
    if summary["command"] == "link design":
        check_link_design(d, path, summary, decoded)
    if summary["command"] == "link mc":
        check_link_mc(d, path, summary, decoded)
    return f"{path}: ok ({stats.message_count} messages on {len(channels)} channels, CRCs valid)"


def check_tcm_scene(path: Path, summary: dict, decoded: dict) -> None:
    """/tcm/scene: the nominal transfer and one marker per TCM named as in summary.json."""
    scene = decoded.get("/tcm/scene", [])
    if len(scene) != 1:
        fail(f"{path}: expected one /tcm/scene update, got {len(scene)}")
    ents = {e.id: e for e in scene[0][1].entities}
    nominal = ents.get("trajectory/nominal")
    if nominal is None or len(nominal.lines) != 1 or len(nominal.lines[0].points) < 100:
        fail(f"{path}: /tcm/scene has no nominal trajectory line strip")
    names = [t["name"] for t in summary["results"]["tcms"]]
    for n in names:
        e = ents.get(f"tcm/{n}")
        if e is None:
            fail(f"{path}: /tcm/scene has no marker for {n}")
        meta = {kv.key: kv.value for kv in e.metadata}
        want = next(t for t in summary["results"]["tcms"] if t["name"] == n)
        if "epoch_utc" in want and meta.get("epoch_utc") != want["epoch_utc"]:
            fail(f"{path}: {n} marker epoch {meta.get('epoch_utc')} vs summary {want['epoch_utc']}")


def prefix(name: str) -> str:
    return "".join(c.lower() for c in name if c.isascii() and c.isalnum())


def check_tcm_mc(d: Path, path: Path, summary: dict, decoded: dict) -> None:
    """/tcm/sample and /tcm/bplane/<tcm> against samples.csv and summary.json, exactly."""
    res = summary["results"]
    ctx = res["context"]
    rows = read_rows(d, "samples.csv", res["samples"])
    samples = one_per_row(path, decoded, "/tcm/sample", rows, "samples")
    for (t, m), row in zip(samples, rows):
        if m.sample != int(row["sample"]) or t != m.sample * 1_000_000_000:
            fail(f"{path}: /tcm/sample {m.sample} out of step with samples.csv row {row['sample']}")
        if m.total_dv_m_s != float(row["total_dv_m_s"]):
            fail(f"{path}: sample {m.sample} total dV {m.total_dv_m_s!r} vs csv {row['total_dv_m_s']!r}")
    for name in ctx["names"]:
        p = prefix(name)
        msgs = one_per_row(path, decoded, f"/tcm/bplane/{p}", rows, "samples")
        for (_, m), row in zip(msgs, rows):
            want_br = ctx["aimpoint_b_r_km"] + float(row[f"{p}_db_r_km"])
            want_bt = ctx["aimpoint_b_t_km"] + float(row[f"{p}_db_t_km"])
            if m.tcm != name or m.b_r_km != want_br or m.b_t_km != want_bt or m.dtca_s != float(row[f"{p}_dtca_s"]):
                fail(f"{path}: {name} sample {m.sample} B-plane point differs from samples.csv")
    totals = [float(r["total_dv_m_s"]) for r in rows]
    mean = sum(totals) / len(totals)
    if not math.isclose(mean, res["total_dv_m_s"]["mean"], rel_tol=1e-12):
        fail(f"{path}: mean total dV {mean} vs summary {res['total_dv_m_s']['mean']}")


def check_link_design(d: Path, path: Path, summary: dict, decoded: dict) -> None:
    """/link/scene and every /link/<asset>/margin against links.csv, exactly; the link
    equation re-added from links.csv and config.toml, with the free-space loss recomputed
    here from range and frequency (20 log10(4 pi d f / c))."""
    import tomllib
    res = summary["results"]
    cfg = tomllib.loads((d / "config.toml").read_text())
    scene = decoded.get("/link/scene", [])
    if len(scene) != 1:
        fail(f"{path}: expected one /link/scene update, got {len(scene)}")
    ids = {e.id for e in scene[0][1].entities}
    for want in ["mars", "lander/track"] + [f"asset/{a['name']}" for a in res["assets"]]:
        if want not in ids:
            fail(f"{path}: /link/scene has no entity {want}")
    rows = list(csv.DictReader(open(d / "links.csv")))
    t0 = min(float(r["t_since_entry_s"]) for r in rows)
    receivers = {}
    for kind in ["orbiter", "flyby", "station"]:
        for a in cfg.get(kind, []):
            receivers[a["name"]] = a["receiver"]
    freq = cfg["transmitter"]["frequency_hz"]
    for a in res["assets"]:
        name = a["name"]
        mine = [r for r in rows if r["asset"] == name]
        msgs = decoded.get(f"/link/{name.replace(' ', '_')}/margin", [])
        if len(msgs) != len(mine) or not mine:
            fail(f"{path}: {len(msgs)} margin messages for {name}, links.csv has {len(mine)} rows")
        rx = receivers[name]
        for (t, m), row in zip(msgs, mine):
            ts = float(row["t_since_entry_s"])
            if m.t_since_entry_s != ts or t != round((ts - t0) * 1e9):
                fail(f"{path}: {name} message at {t} ns out of step with links.csv t = {ts}")
            for field, col in [("margin_db", "margin_db"), ("rx_dbm", "rx_dbm"), ("range_km", "range_km"),
                               ("antenna_angle_deg", "antenna_angle_deg"), ("elevation_deg", "elevation_deg")]:
                if not same(getattr(m, field), num(row[col])):
                    fail(f"{path}: {name} t = {ts} {field} {getattr(m, field)!r} vs csv {row[col]!r}")
            if m.occulted != (row["occulted"] == "true"):
                fail(f"{path}: {name} t = {ts} occultation flag differs")
            fsl = 20.0 * math.log10(4.0 * math.pi * float(row["range_km"]) * 1e3 * freq / 299_792_458.0)
            if abs(fsl - float(row["free_space_loss_db"])) > 1e-9:
                fail(f"{path}: {name} t = {ts} free-space loss {row['free_space_loss_db']} vs {fsl}")
            total = (float(row["eirp_dbm"]) + float(row["g_rx_dbic"]) - rx["rx_circuit_loss_db"] - fsl
                     - rx["polarization_loss_db"] - rx["other_loss_db"] - float(row["plasma_loss_db"]))
            if abs(total - float(row["link_equation_rx_dbm"])) > 1e-9:
                fail(f"{path}: {name} t = {ts} link equation {total} vs {row['link_equation_rx_dbm']}")


def check_link_mc(d: Path, path: Path, summary: dict, decoded: dict) -> None:
    """/link/case against cases.csv and /link/<asset>/trace against traces.csv, exactly; the
    Table 3 link metrics recomputed here from cases.csv (numpy's default "linear" percentile =
    Hyndman & Fan type 7) with the beards and thresholds of summary.json."""
    import numpy as np
    res = summary["results"]
    rows = read_rows(d, "cases.csv", res["cases"])
    recs = one_per_row(path, decoded, "/link/case", rows, "cases")
    for (_, m), row in zip(recs, rows):
        if m.case != int(row["case"]) or m.parachute_s != float(row["parachute_s"]) \
                or m.touchdown_s != float(row["touchdown_s"]):
            fail(f"{path}: /link/case {m.case} differs from cases.csv")
    traces = list(csv.DictReader(open(d / "traces.csv")))
    for asset in res["thresholds_dbm"]:
        mine = [r for r in traces if r["asset"] == asset]
        msgs = decoded.get(f"/link/{asset.replace(' ', '_')}/trace", [])
        if len(msgs) != len(mine) or not mine:
            fail(f"{path}: {len(msgs)} trace messages for {asset}, traces.csv has {len(mine)}")
        for (_, m), row in zip(msgs, mine):
            for f in ["p1_dbm", "p50_dbm", "p99_dbm", "worst_dbm"]:
                if not same(getattr(m, f), num(row[f])):
                    fail(f"{path}: {asset} t = {row['t_since_entry_s']} {f} differs from traces.csv")
    beard = res["beard_db"]
    events = ["entry", "parachute", "lander_separation", "td_plus_1min", "td_plus_5min"]
    for asset, thr in res["thresholds_dbm"].items():
        for k, e in enumerate(events):
            vals = [num(r[f"{prefix(asset)}_rx_{e}_dbm"]) for r in rows]
            vals = [-300.0 if math.isnan(v) else v for v in vals]
            p1 = float(np.percentile(vals, 1.0))
            b = beard["wpa"] if k < 2 else beard["helix"]
            want = p1 - b - thr
            got = next(x["value"] for x in res["metrics"] if x["asset"] == asset and x["metric"] == f"link_at_{e}_db")
            if got is None or abs(got - want) > 1e-9:
                fail(f"{path}: {asset} link_at_{e}_db {got} vs numpy {want}")


def check_mc(d: Path, path: Path, summary: dict, decoded: dict) -> None:
    res = summary["results"]
    probes = [s["probe"] for s in res["nominal_network"]]
    rows = read_rows(d, "trials.csv", res["trials"])
    ok = [r for r in rows if r["status"] == "ok"]
    if len(ok) != res["counts"]["ok"]:
        fail(f"ok trials: csv {len(ok)} vs summary {res['counts']['ok']}")
    trials = one_per_row(path, decoded, "/target/trial", rows, "trials")
    fixes = decoded["/target/landing_site"]
    if len(fixes) != len(ok) * len(probes):
        fail(f"{path}: {len(fixes)} landing sites for {len(ok)} ok trials x {len(probes)} probes")
    for (t, m), row in zip(trials, rows):
        if m.trial != int(row["trial"]) or t != m.trial * 1_000_000_000 or m.status != row["status"]:
            fail(f"{path}: trial record {m.trial} out of step with trials.csv row {row['trial']}")
        for field in ["center_error_km", "shape_error_km", "min_separation_km", "max_separation_km", "avg_separation_km"]:
            if not same(getattr(m, field), num(row[field])):
                fail(f"{path}: trial {m.trial} {field} {getattr(m, field)!r} vs csv {row[field]!r}")
    k = 0
    for row in ok:
        for p in probes:
            t, fix = fixes[k]
            k += 1
            meta = {kv.key: kv.value for kv in fix.metadata}
            if meta.get("probe") != p or meta.get("trial") != row["trial"]:
                fail(f"{path}: landing site {k} is {meta}, expected probe {p} trial {row['trial']}")
            if fix.latitude != float(row[f"lat_{p}_deg"]) or fix.longitude != float(row[f"lon_{p}_deg"]):
                fail(f"{path}: trial {row['trial']} probe {p} site differs from trials.csv")
    # Statistics recomputed from the decoded records equal summary.json's.
    vals = sorted(m.center_error_km for _, m in trials if m.status == "ok")
    mean = sum(vals) / len(vals)
    if not math.isclose(mean, res["center_error_km"]["mean"], rel_tol=1e-12):
        fail(f"{path}: mean center error {mean} vs summary {res['center_error_km']['mean']}")
    if vals[0] != res["center_error_km"]["min"] or vals[-1] != res["center_error_km"]["max"]:
        fail(f"{path}: center error min/max differ from summary.json")


def main() -> None:
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for d in sys.argv[1:]:
        print(check_dir(Path(d)))


if __name__ == "__main__":
    main()

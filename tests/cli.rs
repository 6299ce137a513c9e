//! End-to-end: the built `marsnet` binary, as a user runs it.

mod common;

use common::{marsnet, marsnet_fails, text, write};

/// The number of entries in `dir`.
fn entries(dir: &std::path::Path) -> usize {
    std::fs::read_dir(dir).expect("ls").count()
}

#[test]
fn cli_malformed_scenario_exits_2_naming_file_line_and_key() {
    let tmp = tempfile::tempdir().expect("tempdir");
    write(
        tmp.path(),
        "bad.toml",
        "[probe]\nbeta_kg_m2 = 10.0\nbeta_kgm2 = 12.0\n",
    );
    let err = marsnet_fails(
        &["target", "sweep", "--config", "bad.toml", "--out", "run"],
        tmp.path(),
        2,
        &["bad.toml", "line 3", "beta_kgm2"],
    );
    assert!(
        err.contains("expected one of") && err.contains("beta_kg_m2"),
        "must list allowed keys: {err}"
    );
    assert_eq!(entries(tmp.path()), 1, "no staging left behind");

    write(tmp.path(), "neg.toml", "[probe]\n\nbeta_kg_m2 = -4\n");
    write(tmp.path(), "syntax.toml", "[probe\nbeta_kg_m2 = 1\n");
    // Each case: the arguments after `target sweep`, and what stderr must name.
    let cases: [(&[&str], &[&str]); 5] = [
        (
            &["--config", "neg.toml", "--out", "run"],
            &["line 3", "probe.beta_kg_m2", "> 0"],
        ),
        (&["--config", "syntax.toml"], &["line 1"]),
        (
            &["--set", "entry.speed_m_s=fast"],
            &["--set entry.speed_m_s=fast"],
        ),
        (&["--config", "missing.toml"], &["missing.toml"]),
        (&["--set", "atmosphere.file=nope.csv"], &["nope.csv"]),
    ];
    for (args, needles) in cases {
        marsnet_fails(
            &[&["target", "sweep"], args].concat(),
            tmp.path(),
            2,
            needles,
        );
    }
}

#[test]
fn cli_entry_tables_name_the_line_and_key_of_an_unknown_or_bad_key() {
    // Both `[entry]` readers (target's EntryInterface, link's EntryState) read key by key over
    // their defaults; the error must still point at the offending key, as a derived reader does.
    let tmp = tempfile::tempdir().expect("tempdir");
    write(
        tmp.path(),
        "link.toml",
        "[edl.entry]\nfpa_deg = -11.5\nfoo = 1\n",
    );
    write(
        tmp.path(),
        "frame.toml",
        "[edl.entry]\nvelocity_frame = \"sideways\"\n",
    );
    write(
        tmp.path(),
        "target.toml",
        "[entry]\nvelocity_frame = \"inertial\"\n",
    );
    let cases: [(&str, &str, &[&str]); 3] = [
        (
            "link",
            "link.toml",
            &["line 3", "key `foo`", "velocity_frame"],
        ),
        (
            "link",
            "frame.toml",
            &["line 2", "key `velocity_frame`", "planet-relative"],
        ),
        (
            "target",
            "target.toml",
            &["line 2", "key `velocity_frame`", "heading_deg"],
        ),
    ];
    for (command, file, needles) in cases {
        let sub = if command == "link" { "design" } else { "sweep" };
        marsnet_fails(
            &[command, sub, "--config", file, "--out", "run"],
            tmp.path(),
            2,
            needles,
        );
    }
}

#[test]
fn cli_analysis_failure_exits_1_and_leaves_nothing() {
    // A grazing entry skips out: the central trajectory misses the planet.
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_fails(
        &[
            "target",
            "sweep",
            "--set",
            "entry.fpa_deg=-0.5",
            "--out",
            "run",
        ],
        tmp.path(),
        1,
        &["misses the planet"],
    );
    assert_eq!(entries(tmp.path()), 0, "nothing written");
}

#[test]
fn cli_scenarios_list_and_show() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(&["scenarios"], tmp.path());
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        s.lines()
            .any(|l| l.starts_with("cerberus-network") && l.contains("target")),
        "{s}"
    );
    let out = marsnet(&["scenarios", "show", "cerberus-network"], tmp.path());
    assert!(out.status.success());
    let shown = text(&out.stdout);
    assert!(shown.contains("beta_kg_m2 = 10.0"), "{shown}");
    // Must list what exists.
    marsnet_fails(
        &["scenarios", "show", "nope"],
        tmp.path(),
        2,
        &["cerberus-network"],
    );
}

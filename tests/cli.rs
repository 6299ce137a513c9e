//! End-to-end: the built `marsnet` binary, as a user runs it.

mod common;

use common::{marsnet, text};

#[test]
fn cli_malformed_scenario_exits_2_naming_file_line_and_key() {
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(
        tmp.path().join("bad.toml"),
        "[probe]\nbeta_kg_m2 = 10.0\nbeta_kgm2 = 12.0\n",
    )
    .expect("write");
    let out = marsnet(
        &["target", "sweep", "--config", "bad.toml", "--out", "run"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("bad.toml") && err.contains("line 3") && err.contains("beta_kgm2"),
        "{err}"
    );
    assert!(
        err.contains("expected one of") && err.contains("beta_kg_m2"),
        "must list allowed keys: {err}"
    );
    assert!(
        !tmp.path().join("run").exists(),
        "a failed run must leave no output"
    );
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("ls").count(),
        1,
        "no staging left behind"
    );

    std::fs::write(tmp.path().join("neg.toml"), "[probe]\n\nbeta_kg_m2 = -4\n").expect("write");
    let out = marsnet(
        &["target", "sweep", "--config", "neg.toml", "--out", "run"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("line 3") && err.contains("probe.beta_kg_m2") && err.contains("> 0"),
        "{err}"
    );

    std::fs::write(tmp.path().join("syntax.toml"), "[probe\nbeta_kg_m2 = 1\n").expect("write");
    let out = marsnet(&["target", "sweep", "--config", "syntax.toml"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("line 1"),
        "{}",
        text(&out.stderr)
    );

    let out = marsnet(
        &["target", "sweep", "--set", "entry.speed_m_s=fast"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--set entry.speed_m_s=fast"), "{err}");

    let out = marsnet(&["target", "sweep", "--config", "missing.toml"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("missing.toml"));

    let out = marsnet(
        &["target", "sweep", "--set", "atmosphere.file=nope.csv"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("nope.csv"), "{err}");
}

#[test]
fn cli_analysis_failure_exits_1_and_leaves_nothing() {
    // A grazing entry skips out: the central trajectory misses the planet.
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(
        &[
            "target",
            "sweep",
            "--set",
            "entry.fpa_deg=-0.5",
            "--out",
            "run",
        ],
        tmp.path(),
    );
    let err = text(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("misses the planet"), "{err}");
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("ls").count(),
        0,
        "nothing written"
    );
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
    let out = marsnet(&["scenarios", "show", "nope"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("cerberus-network"),
        "must list what exists"
    );
}

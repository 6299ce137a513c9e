//! Hostile `tcm` scenario values (issue 20, items 5 and 11): each is refused while the scenario
//! loads (the CLI's exit 2), with the problem at the key that causes it, instead of running for
//! minutes or flying nonsense.

use marsnet_scenario::{Origin, Override, Source, load};
use marsnet_tcm::scenario::TcmScenario;

/// `source` with the `--set` overrides `sets`, loaded as the CLI loads it (`Err`: the
/// message).
fn load_with(source: &Source, sets: &[&str]) -> Result<TcmScenario, String> {
    let sets: Vec<Override> = sets.iter().map(|s| s.parse().expect("key=value")).collect();
    load(source, &sets)
        .map(|l| l.scenario)
        .map_err(|e| e.to_string())
}

/// Each `(override, key, needle)` on the embedded `phoenix-open`: refused with a problem at
/// `key` whose message contains `needle`.
fn assert_refused(cases: &[(&str, &str, &str)]) {
    let open = Source::embedded("phoenix-open", "tcm").expect("embedded");
    for (set, key, needle) in cases {
        let m = load_with(&open, &[set]).expect_err(set);
        let problem = m.split_once(&format!("key `{key}`: ")).map(|(_, p)| p);
        let ok = problem.is_some_and(|p| p.contains(needle));
        assert!(ok, "{set}: expected `{needle}` at `{key}`, got:\n{m}");
    }
}

#[test]
fn refuses_an_ephemeris_step_giving_more_than_20000_nodes() {
    let nodes = "at most 20000 nodes over the 7424 h ephemeris span";
    assert_refused(&[
        (
            "trajectory.ephemeris_step_h=1e-6",
            "trajectory.ephemeris_step_h",
            nodes,
        ),
        (
            "trajectory.ephemeris_step_h=0.3",
            "trajectory.ephemeris_step_h",
            ">= 0.371 h",
        ),
        (
            "bias.delta_tca_h=1e9",
            "bias.delta_tca_h",
            "between -720 and 720 h",
        ),
    ]);
    let open = Source::embedded("phoenix-open", "tcm").expect("embedded");
    let sc = load_with(&open, &["trajectory.ephemeris_step_h=0.5"]).expect("0.5 h loads");
    assert_eq!(sc.trajectory.ephemeris_step_h, 0.5);
}

#[test]
fn refuses_a_tcm2_bias_beyond_20000_km() {
    let bias = "between -20000 and 20000 km";
    assert_refused(&[
        (
            "mc.tcm2_radial_bias_km=1e12",
            "mc.tcm2_radial_bias_km",
            bias,
        ),
        (
            "mc.tcm2_radial_bias_km=-2.1e4",
            "mc.tcm2_radial_bias_km",
            bias,
        ),
    ]);
}

/// A scenario file of PHX Open with the schedule `TCM-1` at L+10d, `TCM-2` at L+60d whose
/// tables end with `extra` each (`[[tcm]]` lines, e.g. an `od`).
fn two_tcms(extra: [&str; 2]) -> Source {
    let tcm = |name: &str, time: &str, extra: &str| {
        format!("[[tcm]]\nname = \"{name}\"\ntime = \"{time}\"\n{extra}\n")
    };
    let text = tcm("TCM-1", "L+10d", extra[0]) + &tcm("TCM-2", "L+60d", extra[1]);
    Source {
        origin: Origin::File("two-tcms.toml".into()),
        text,
    }
}

#[test]
fn refuses_a_tcm_without_od() {
    let m = load_with(&two_tcms(["od = { sigma_b_r_km = 10.0 }", ""]), &[]).expect_err("no od");
    assert!(
        m.contains("key `tcm[1].od`") && m.contains("is required"),
        "{m}"
    );
    assert!(!m.contains("tcm[0].od"), "TCM-1 gives its od: {m}");
    let sc = load_with(&two_tcms(["od = {}", "od = {}"]), &[]).expect("explicit zero OD errors");
    assert_eq!(sc.tcms[1].od.sigma_b_r_km, 0.0);
}

#[test]
fn refuses_more_than_100_tcms() {
    let mut source = two_tcms(["od = {}", "od = {}"]);
    for k in 3..=101 {
        let time = format!("E-{}h", 400 - k);
        source.text += &format!("[[tcm]]\nname = \"TCM-{k}\"\ntime = \"{time}\"\nod = {{}}\n");
    }
    let m = load_with(&source, &[]).expect_err("101 TCMs");
    let ok = m.contains("key `tcm`") && m.contains("must be at most 100 [[tcm]] tables (got 101)");
    assert!(ok, "{m}");
}

#[test]
fn refuses_od_sigmas_beyond_the_sphere_of_influence() {
    let od = "od = { sigma_b_r_km = 1e9, sigma_b_t_km = 1.0, rho = 0.0, sigma_ltof_s = 1e9 }";
    let m = load_with(&two_tcms([od, "od = {}"]), &[]).expect_err("huge sigmas");
    for needle in [
        "key `tcm[0].od.sigma_b_r_km`: must be between 0 and 1e6 km",
        "key `tcm[0].od.sigma_ltof_s`: must be between 0 and 1e6 s",
    ] {
        assert!(m.contains(needle), "`{needle}` not in:\n{m}");
    }
}

#[test]
fn refuses_transfers_shorter_than_30_days() {
    let arrival = "trajectory.arrival_utc=2007-08-04T00:00:00 UTC";
    let days = "must be 30 to 1500 days after launch (got 1.0 days)";
    assert_refused(&[(arrival, "trajectory.arrival_utc", days)]);
}

#[test]
fn refuses_unbounded_injection_execution_and_convergence_values() {
    assert_refused(&[
        ("injection.smaa_km=1e12", "injection.smaa_km", "<= 5e6 km"),
        (
            "injection.noncritical_sigma_m_s=1e6",
            "injection.noncritical_sigma_m_s",
            "between 0 and 100 m/s",
        ),
        (
            "mc.min_burn_m_s=1e3",
            "mc.min_burn_m_s",
            "between 0 and 1 m/s",
        ),
        ("trajectory.tol_b_m=1e9", "trajectory.tol_b_m", "<= 10000 m"),
        ("trajectory.tol_t_s=1e9", "trajectory.tol_t_s", "<= 60 s"),
    ]);
}

#[test]
fn refuses_unknown_retarget_tcm_out_of_range_shifts_pcs_and_stage_sigma() {
    assert_refused(&[
        (
            "mc.retarget.tcm=\"TCM-9\"",
            "mc.retarget.tcm",
            "must name a [[tcm]] (TCM-1, TCM-2, TCM-3, TCM-4, TCM-5, TCM-6)",
        ),
        (
            "mc.retarget={tcm=\"TCM-1\", delta_lon_deg=1e9}",
            "mc.retarget.delta_lon_deg",
            "between -360 and 360 deg",
        ),
        (
            "mc.retarget={tcm=\"TCM-1\", lat_deg=80.0, delta_lat_deg=20.0}",
            "mc.retarget.delta_lat_deg",
            "lat_deg + delta_lat_deg within [-90, 90]",
        ),
        ("injection.pcs=0.2", "injection.pcs", "between 0.5 and 1"),
        (
            "injection.capability_sigma_m_s=1e6",
            "injection.capability_sigma_m_s",
            "between 0 and 200 m/s",
        ),
    ]);
    let open = Source::embedded("phoenix-open", "tcm").expect("embedded");
    let m = load_with(&open, &["mc.joint_tcm3=true", "mc.joint_tcm12=false"]).expect_err("tcm3");
    assert!(
        m.contains("key `mc.joint_tcm3`: adds TCM-3 to the TCM-1/2 joint optimization"),
        "{m}"
    );
}

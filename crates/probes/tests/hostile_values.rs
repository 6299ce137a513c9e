//! Hostile `target` scenario values (issue 20, items 5 and 11): each is refused while the
//! scenario loads (the CLI's exit 2), with the problem at the key that causes it.

use marsnet_probes::TargetScenario;
use marsnet_scenario::load_embedded;

/// The embedded `cerberus-network` with the `--set` overrides `sets`, loaded as the CLI loads
/// it (`Err`: the message).
fn with(sets: &[&str]) -> Result<TargetScenario, String> {
    load_embedded("cerberus-network", "target", sets)
        .map(|l| l.scenario)
        .map_err(|e| e.to_string())
}

/// Each `(override, key, needle)`: refused with a problem at `key` whose message contains
/// `needle`.
fn assert_refused(cases: &[(&str, &str, &str)]) {
    for (set, key, needle) in cases {
        let m = with(&[set]).expect_err(set);
        let problem = m.split_once(&format!("key `{key}`: ")).map(|(_, p)| p);
        assert!(
            problem.is_some_and(|p| p.contains(needle)),
            "{set}: expected `{needle}` at `{key}`, got:\n{m}"
        );
    }
}

#[test]
fn refuses_entries_above_1000_km_or_faster_than_20_km_s() {
    assert_refused(&[
        (
            "entry.altitude_m=1e12",
            "entry.altitude_m",
            "within (0, 1e6] m",
        ),
        (
            "entry.altitude_m=-5",
            "entry.altitude_m",
            "within (0, 1e6] m",
        ),
        (
            "entry.speed_m_s=1e9",
            "entry.speed_m_s",
            "within (0, 20000] m/s",
        ),
    ]);
}

#[test]
fn refuses_flight_searches_beyond_a_year() {
    let year = "within (0, 365] days";
    assert_refused(&[(
        "integrator.max_flight_days=1e9",
        "integrator.max_flight_days",
        year,
    )]);
}

#[test]
fn refuses_jettison_speeds_beyond_100_m_s() {
    assert_refused(&[
        (
            "design.jettison_speed_m_s=1e6",
            "design.jettison_speed_m_s",
            "(0, 100] m/s",
        ),
        (
            "sweep.speeds_cm_s=[10, 1e9]",
            "sweep.speeds_cm_s[1]",
            "(0, 10000] cm/s",
        ),
        (
            "sweep.separations_speed_cm_s=1e9",
            "sweep.separations_speed_cm_s",
            "cm/s",
        ),
    ]);
    // The CLI test of a bracket without a root still reaches the design at 5 m/s.
    assert!(with(&["design.jettison_speed_m_s=5"]).is_ok());
}

#[test]
fn refuses_sweep_and_network_lists_beyond_their_limits() {
    let speeds = format!("sweep.speeds_cm_s=[{}]", vec!["10"; 1001].join(","));
    let headings = format!("design.demo.headings_deg=[{}]", vec!["90"; 361].join(","));
    let pair = |k| format!("{{name = \"P{k}\", downrange_km = {k}.0, crossrange_km = 0.0}}");
    let pairs: Vec<String> = (1..=101).map(pair).collect();
    let pairs = format!("design.pairs=[{}]", pairs.join(","));
    assert_refused(&[
        (
            &speeds,
            "sweep.speeds_cm_s",
            "at most 1000 values (got 1001)",
        ),
        (
            &headings,
            "design.demo.headings_deg",
            "at most 360 headings (got 361)",
        ),
        (&pairs, "design.pairs", "at most 100 pairs (got 101)"),
    ]);
}

#[test]
fn refuses_spacecraft_masses_beyond_100_t() {
    assert_refused(&[
        (
            "mc.carrier_mass_kg=1e30",
            "mc.carrier_mass_kg",
            "(0, 1e5] kg",
        ),
        ("mc.probe_mass_kg=1e30", "mc.probe_mass_kg", "(0, 1e5] kg"),
    ]);
}

//! Hostile `link` scenario values (issue 20, items 5, 9 and 11): each is refused while the
//! scenario loads (the CLI's exit 2), with the problem at the key that causes it, instead of
//! allocating gigabytes, running for minutes or failing later without a key.

use marsnet_link::scenario::LinkScenario;
use marsnet_scenario::load_embedded;

/// The embedded `insight-2018` with the `--set` overrides `sets`, loaded as the CLI loads it
/// (`Err`: the message).
fn with(sets: &[&str]) -> Result<LinkScenario, String> {
    load_embedded("insight-2018", "link", sets)
        .map(|l| l.scenario)
        .map_err(|e| e.to_string())
}

/// Each `(override, key, needle)`: the override alone is refused with a problem at `key`
/// whose message contains `needle`, and with no problem elsewhere.
fn assert_refused(cases: &[(&str, &str, &str)]) {
    for (set, key, needle) in cases {
        let m = with(&[set]).expect_err(set);
        let at = format!("key `{key}`: ");
        let problem = m.split_once(&at).map(|(_, p)| p);
        let ok = problem.is_some_and(|p| p.contains(needle)) && m.lines().count() == 1;
        assert!(ok, "{set}: expected `{needle}` at `{key}` only, got:\n{m}");
    }
}

#[test]
fn refuses_grid_steps_giving_more_than_200000_samples() {
    let many = "at most 200000 samples";
    assert_refused(&[
        ("timeline.step_s=1e-6", "timeline.step_s", many),
        ("dte.sub_mars_step_s=1e-6", "dte.sub_mars_step_s", many),
        ("marco_map.step_s=1e-6", "marco_map.step_s", many),
        ("edl.output_step_s=1e-6", "edl.output_step_s", many),
        (
            "dte.sub_mars_step_s=1e6",
            "dte.sub_mars_step_s",
            "in (0, 3600] s",
        ),
    ]);
}

#[test]
fn fine_grids_over_short_spans_still_load() {
    let sc = with(&["timeline.step_s=0.05", "marco_map.step_s=0.05"]).expect("0.05 s loads");
    assert_eq!(sc.timeline.step_s, 0.05);
    // A shorter EDL search shortens the longest span, so a finer grid fits.
    let sc = with(&["edl.max_flight_s=600", "timeline.step_s=0.02"]).expect("0.02 s loads");
    assert!(
        sc.latest_touchdown_s() < 2100.0,
        "{}",
        sc.latest_touchdown_s()
    );
    let e = with(&["timeline.step_s=0.02"]).expect_err("0.02 s over the full search");
    assert!(
        e.contains("key `timeline.step_s`: must be >= 4.388e-2 s"),
        "{e}"
    );
}

#[test]
fn refuses_timelines_beyond_12_hours_of_entry_and_touchdown() {
    let half_day = "(at most 12 h";
    assert_refused(&[
        (
            "timeline.after_touchdown_s=1e9",
            "timeline.after_touchdown_s",
            half_day,
        ),
        ("timeline.start_s=-1e9", "timeline.start_s", half_day),
    ]);
}

#[test]
fn refuses_edl_searches_that_stretch_the_grids() {
    assert_refused(&[
        ("edl.max_flight_s=1e9", "edl.max_flight_s", "in (0, 3600] s"),
        (
            "edl.sequence.heatshield_delay_s=1e9",
            "edl.sequence.heatshield_delay_s",
            "in [0, 600] s",
        ),
        (
            "edl.sequence.separation_height_m=1e5",
            "edl.sequence.separation_height_m",
            "in (0, 20000] m",
        ),
        (
            "edl.powered_descent.touchdown_speed_m_s=1e-9",
            "edl.powered_descent.touchdown_speed_m_s",
            "in [0.1, 100] m/s",
        ),
    ]);
}

#[test]
fn refuses_maps_and_monte_carlos_beyond_their_work_limits() {
    assert_refused(&[
        (
            "marco_map.points=1000",
            "marco_map.points",
            "at most 5e8 link evaluations",
        ),
        ("mc.cases=1000000", "mc.cases", "at most 1e9 values"),
    ]);
    let m = with(&["phasing.rows=4000", "phasing.columns=4000"]).expect_err("16e6 cells");
    assert!(
        m.contains("key `phasing.rows`: must be at most 250 with 4000 phasing.columns"),
        "{m}"
    );
}

#[test]
fn refuses_more_than_100_assets_of_a_kind() {
    let station = r#"{name = "S", lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0}"#;
    let stations: Vec<String> = (0..101)
        .map(|k| station.replace("\"S\"", &format!("\"S{k}\"")))
        .collect();
    let set = format!("station=[{}]", stations.join(","));
    assert_refused(&[(&set, "station", "at most 100 [[station]] tables (got 101)")]);
}

#[test]
fn refuses_the_entries_target_refuses() {
    assert_refused(&[
        (
            "edl.entry.altitude_m=-5",
            "edl.entry.altitude_m",
            "within (0, 1e6] m",
        ),
        (
            "edl.entry.fpa_deg=5",
            "edl.entry.fpa_deg",
            "(descending) (got 5)",
        ),
        (
            "edl.entry.speed_m_s=1e9",
            "edl.entry.speed_m_s",
            "(0, 20000] m/s",
        ),
        (
            "edl.entry.lat_deg=95",
            "edl.entry.lat_deg",
            "within (-90, 90)",
        ),
    ]);
}

#[test]
fn refuses_integrator_tolerances_at_their_keys() {
    assert_refused(&[
        (
            "edl.tolerances.rtol=0",
            "edl.tolerances.rtol",
            "within (0, 1e-2)",
        ),
        (
            "edl.tolerances.max_step_s=0",
            "edl.tolerances.max_step_s",
            "> 0 s",
        ),
        (
            "edl.tolerances.atol_position_m=0",
            "edl.tolerances.atol_position_m",
            "> 0 m",
        ),
        (
            "edl.tolerances.atol_velocity_m_s=-1",
            "edl.tolerances.atol_velocity_m_s",
            "> 0",
        ),
        (
            "edl.tolerances.event_time_tol_s=1",
            "edl.tolerances.event_time_tol_s",
            "1 ms",
        ),
    ]);
}

#[test]
fn refuses_transmitters_outside_radio_bands_and_spacecraft_powers() {
    assert_refused(&[
        (
            "transmitter.frequency_hz=1e30",
            "transmitter.frequency_hz",
            "Ka band",
        ),
        (
            "transmitter.frequency_hz=1000",
            "transmitter.frequency_hz",
            "30 MHz VHF",
        ),
        (
            "transmitter.tx_power_dbm=1000",
            "transmitter.tx_power_dbm",
            "1 kW",
        ),
    ]);
}

#[test]
fn refuses_unbounded_monte_carlo_dispersions() {
    assert_refused(&[
        (
            "mc.entry_time_3sigma_s=1e9",
            "mc.entry_time_3sigma_s",
            "in [0, 600] s",
        ),
        (
            "mc.orbiter_timing_3sigma_s=1e9",
            "mc.orbiter_timing_3sigma_s",
            "[0, 600] s",
        ),
        (
            "mc.flyby_time_3sigma_s=1e9",
            "mc.flyby_time_3sigma_s",
            "[0, 600] s",
        ),
        (
            "mc.flyby_b_3sigma_km=1e12",
            "mc.flyby_b_3sigma_km",
            "[0, 10000] km",
        ),
        (
            "mc.entry_fpa_3sigma_deg=45",
            "mc.entry_fpa_3sigma_deg",
            "[0, 10) deg",
        ),
        (
            "mc.entry_heading_3sigma_deg=45",
            "mc.entry_heading_3sigma_deg",
            "[0, 10) deg",
        ),
        (
            "mc.entry_speed_3sigma_m_s=1e6",
            "mc.entry_speed_3sigma_m_s",
            "[0, 1000) m/s",
        ),
        (
            "mc.wrist_amplitude_max_deg=1e3",
            "mc.wrist_amplitude_max_deg",
            "[0, 90] deg",
        ),
        ("mc.beard_wpa_db=1e3", "mc.beard_wpa_db", "[0, 30] dB"),
    ]);
}

#[test]
fn refuses_epochs_that_are_no_mission() {
    let launch = "mission.launch_utc=2018-11-20T00:00:00 UTC";
    let far = r#"dte.cases=[{launch_date = "2029-05-05", entry_utc = "2030-01-01T00:00:00 UTC"}]"#;
    let late = r#"dte.cases=[{launch_date = "2018-11-20", entry_utc = "2018-11-26T19:39:00 UTC"}]"#;
    assert_refused(&[
        (
            late,
            "dte.cases[0].launch_date",
            "30 to 1500 days before its entry_utc",
        ),
        (
            launch,
            "mission.launch_utc",
            "30 to 1500 days before mission.entry_utc",
        ),
        (
            far,
            "dte.cases[0].entry_utc",
            "within 366 days of mission.entry_utc",
        ),
    ]);
}

/// Issue 20 item 12: a bad planet constant is named at its own key and blamed on the `--set`
/// (it used to be `edl.mu_m3_s2`, "default value").
#[test]
fn a_bad_planet_constant_is_named_at_its_key() {
    let m = with(&["edl.body.mu_m3_s2=0"]).expect_err("μ = 0");
    assert!(
        m.starts_with("--set edl.body.mu_m3_s2=0: key `edl.body.mu_m3_s2`: mu_m3_s2 = 0 is not a physical value"),
        "{m}"
    );
}

#[test]
fn refuses_doppler_figures_and_nose_radii_out_of_range() {
    assert_refused(&[
        (
            "doppler.cases_drawn=5000",
            "doppler.cases_drawn",
            "0..=1000",
        ),
        (
            "edl.aeroshell.nose_radius_m=500",
            "edl.aeroshell.nose_radius_m",
            "(0, 100] m",
        ),
    ]);
    // Zero is refused by the EDL's own check and the scenario's range, both at the key.
    let m = with(&["edl.aeroshell.nose_radius_m=0"]).expect_err("nose radius 0");
    assert!(m.contains("key `edl.aeroshell.nose_radius_m`"), "{m}");
    assert!(with(&["doppler.cases_drawn=0"]).is_ok());
}

//! The catalogue (`marsnet_catalog`): every command names its study, a trade runs analyses.

use marsnet_catalog::{COMMANDS, info, point_runner};
use marsnet_engine::ScenarioChoice;

#[test]
fn every_command_names_its_study() {
    for c in COMMANDS {
        assert_eq!(info(c).expect(c).name(), c);
    }
    let e = info("target flyby").expect_err("unknown");
    assert!(e.to_string().contains("target mc"), "{e}");
    assert!(e.is_input());
}

#[test]
fn only_monte_carlo_commands_and_trade_have_trials() {
    for c in COMMANDS {
        assert_eq!(
            info(c).expect(c).trials.is_some(),
            c.ends_with(" mc"),
            "{c}"
        );
    }
    assert!(info("trade").expect("trade").trials.is_some());
}

#[test]
fn a_trade_runs_analyses_only() {
    assert_eq!(info("trade").expect("trade").name(), "trade");
    let choice = ScenarioChoice::Default;
    assert!(point_runner("tcm mc", &choice).is_ok());
    let e = point_runner("trade", &choice)
        .err()
        .expect("not a trade of trades");
    assert!(e.contains("not an analysis command"), "{e}");
    let e = point_runner("tcm mc", &ScenarioChoice::Embedded("insight-2018".into()))
        .err()
        .expect("a link scenario for tcm");
    assert!(e.contains("insight-2018"), "{e}");
}

/// Truth: the runs one by one. The points of a trade share the designs their varied keys do
/// not touch (`marsnet_engine::SharedStore`): `tcm mc` points that differ in the launch
/// vehicle's PCS reuse one nominal design, a point that moves TCM-1 designs anew, and every
/// point's results equal a run on a runner of its own (nothing shared).
#[test]
fn trade_points_share_a_design_the_varied_key_leaves_alone_with_identical_results() {
    use marsnet_scenario::Override;
    let choice = ScenarioChoice::Default;
    let sets =
        |s: &[&str]| -> Vec<Override> { s.iter().map(|x| x.parse().expect("set")).collect() };
    let points = [
        sets(&["mc.samples=300", "injection.pcs=0.99"]),
        sets(&["mc.samples=300", "injection.pcs=0.95"]),
        sets(&["mc.samples=300", "tcm[TCM-1].time=\"L+15d\""]),
    ];
    let shared = point_runner("tcm mc", &choice).expect("runner");
    let mut counts = Vec::new();
    for p in &points {
        let got = shared.run(p).expect("shared point");
        let alone = point_runner("tcm mc", &choice)
            .expect("runner")
            .run(p)
            .expect("point alone");
        assert_eq!(got, alone, "{p:?}");
        counts.push(shared.shared_counts());
    }
    println!("(designs computed, reused) after each point: {counts:?}");
    assert_eq!(counts, [(1, 0), (1, 1), (2, 1)]);
}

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

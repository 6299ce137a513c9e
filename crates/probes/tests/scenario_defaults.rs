//! The shipped scenario file and the code's defaults must say the same thing: a user who edits
//! a copy of `cerberus-network.toml` and one who writes only the keys they change get the same
//! baseline.

mod common;

use marsnet_probes::TargetScenario;

#[test]
fn embedded_cerberus_network_equals_code_defaults() {
    let embedded = common::cerberus();
    let defaults = TargetScenario::default();
    assert_eq!(
        embedded, defaults,
        "configs/scenarios/cerberus-network.toml and TargetScenario::default() disagree"
    );
}

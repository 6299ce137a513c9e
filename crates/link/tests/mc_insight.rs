//! `link mc` on the embedded InSight scenario.
#![allow(clippy::unwrap_used, missing_docs)]

use marsnet_link::design::{ephemeris, run_with};
use marsnet_link::mc::{results_of, run_cases};
use marsnet_link::relay::Epoch;
use marsnet_link::scenario::LinkScenario;
use marsnet_stats::ProgressOptions;

fn quiet() -> ProgressOptions {
    ProgressOptions {
        enabled: false,
        label: String::new(),
    }
}

#[test]
fn diag_mc() {
    let sc = LinkScenario::default();
    let (eph, entry) = ephemeris(&sc).unwrap();
    let d = run_with(&sc, &eph, entry).unwrap();
    let ep = Epoch {
        eph: &eph,
        entry_tdb_s: entry,
    };
    let t = std::time::Instant::now();
    let cases: Vec<u64> = (0..sc.mc.cases as u64).collect();
    let r = run_cases(&sc, &d, ep, &cases, &quiet()).unwrap();
    println!("{} cases in {:.2} s", r.len(), t.elapsed().as_secs_f64());
    let res = results_of(&sc, &d, &r);
    println!("{:?}", res.event_times);
    for m in &res.metrics {
        println!(
            "{:12} {:40} {:?}",
            m.asset,
            m.metric,
            m.value.map(|v| (v * 10.0).round() / 10.0)
        );
    }
}

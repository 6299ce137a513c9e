//! `link design` on the default InSight scenario: event values and qualitative findings.
#![allow(clippy::unwrap_used, missing_docs)]

use marsnet_link::design::{EVENT_KEYS, run};
use marsnet_link::scenario::LinkScenario;

#[test]
fn insight_default_prints() {
    let sc = LinkScenario::default();
    let t0 = std::time::Instant::now();
    let d = run(&sc).unwrap();
    println!("design in {:.2} s", t0.elapsed().as_secs_f64());
    println!("events {:?}", d.track.edl.events);
    println!("site {:?}", d.site_solution);
    println!(
        "approach {:?} |vinf| {:.1}",
        d.approach,
        d.approach.vinf_icrf_m_s.norm()
    );
    if let Some(l) = d.lambert_vinf_icrf_m_s {
        println!(
            "lambert vinf {:.1} m/s, angle to lander {:.2} deg",
            l.norm(),
            l.angle(&d.approach.vinf_icrf_m_s).to_degrees()
        );
    }
    for a in &d.assets {
        println!("--- {}", a.asset.name);
        for (k, s) in EVENT_KEYS.iter().zip(&a.at_events) {
            println!(
                "  {k:18} rx {:?} margin {:?} range {:.0} km cone {:.1} clock {:.1} rxcone {:.1} el {:.1} stel {:.1} occ {}",
                s.rx_dbm().map(|v| (v * 10.0).round() / 10.0),
                s.margin_db().map(|v| (v * 10.0).round() / 10.0),
                s.range_m() / 1e3,
                s.tx_cone_deg,
                s.tx_clock_deg,
                s.rx_cone_deg,
                s.elevation_deg,
                s.station_elevation_deg,
                s.occulted
            );
        }
        let vis: Vec<_> = a.series.iter().filter(|s| !s.occulted).collect();
        let minm = a
            .series
            .iter()
            .filter(|s| s.t_s >= -120.0 && !(48.0..=100.0).contains(&s.t_s))
            .filter_map(|s| s.margin_db())
            .fold(f64::INFINITY, f64::min);
        println!(
            "  visible {} of {}, min margin in relay window (no plasma) {:.1}",
            vis.len(),
            a.series.len(),
            minm
        );
    }
    for r in d.dte.iter().take(3).chain(d.dte.iter().rev().take(1)) {
        println!("{r:?}");
    }
    println!(
        "sub-Mars first {:?} last {:?}",
        d.sub_mars.first(),
        d.sub_mars.last()
    );
    println!("phasing window {:?}", d.phasing.window);
    println!(
        "marco best {:?} lander B {:?}",
        d.marco.best, d.marco.lander_b_km
    );
    let n_none = d.marco.min_margin_db.iter().filter(|v| v.is_none()).count();
    println!(
        "marco map: {} nodes, {} occulted",
        d.marco.min_margin_db.len(),
        n_none
    );
}

#[test]
fn diag_mro_track() {
    use marsnet_dynamics::ephemeris::{Body, Ephemeris};
    use marsnet_dynamics::mars_orientation::icrf_to_body_fixed;
    use marsnet_link::design::{ephemeris, nominal_track};
    use marsnet_link::relay::{Epoch, RelayAsset};
    let sc = LinkScenario::default();
    let (eph, entry) = ephemeris(&sc).unwrap();
    let (track, _) = nominal_track(&sc).unwrap();
    let ep = Epoch {
        eph: &eph,
        entry_tdb_s: entry,
    };
    let a = RelayAsset::orbiter(&sc, &sc.orbiters[0], ep).unwrap();
    let td = track.touchdown_s();
    let sun = -eph.position_icrf(Body::Mars, entry + td).unwrap();
    let sun_f = icrf_to_body_fixed(entry + td) * sun;
    let sun_lon = sun_f.y.atan2(sun_f.x).to_degrees();
    let site_lon = sc.mission.site_lon_deg;
    println!(
        "EOT {:.3} deg",
        marsnet_linkbudget::assets::orbiter::mars_equation_of_time_deg(entry)
    );
    println!(
        "subsolar lon {sun_lon:.2}, site lon {site_lon:.2}, LTST at site {:.2} h",
        12.0 + (site_lon - sun_lon) / 15.0
    );
    for k in 0..30 {
        let t = -420.0 + 40.0 * k as f64;
        let p = a.point_at(ep, t).unwrap().r_fixed_m;
        let lat = (p.z / p.norm()).asin().to_degrees();
        let lon = p.y.atan2(p.x).to_degrees();
        let l = track.state_at(t).unwrap().r_fixed_m;
        println!(
            "t {t:6.0}  MRO lat {lat:7.2} lon {lon:7.2} | lander lat {:6.2} lon {:7.2}",
            (l.z / l.norm()).asin().to_degrees(),
            l.y.atan2(l.x).to_degrees()
        );
    }
}

#[test]
fn diag_series() {
    let mut sc = LinkScenario::default();
    sc.orbiters[0].mean_anomaly_at_entry_deg = std::env::var("M")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(69.4);
    let d = run(&sc).unwrap();
    for a in &d.assets {
        println!("--- {}", a.asset.name);
        let mut line = String::new();
        for s in a.series.iter().step_by(20) {
            line.push_str(&format!(
                "{:.0}:{}/{:.0} ",
                s.t_s,
                s.margin_db().map_or("occ".into(), |m| format!("{m:.1}")),
                s.tx_cone_deg
            ));
        }
        println!("{line}");
    }
}

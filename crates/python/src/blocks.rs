//! The building blocks a Python user scripts with: the embedded scenarios and their resolved
//! form, the atmosphere density, one probe flight, the link equation. Each calls the function
//! the analysis itself calls, on a scenario loaded as the CLI loads it.

use std::path::PathBuf;

use marsnet_catalog::{Visit, with_study};
use marsnet_dynamics::frames::{PlanetRelative, inertial_to_fixed};
use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::trajectory::fly_to_surface_with;
use marsnet_engine::Study;
use marsnet_linkbudget::budget::LinkParams;
use marsnet_probes::TargetScenario;
use marsnet_probes::delivery::{Delivery, Outcome};
use marsnet_scenario::{Loaded, Override, Source, embedded, embedded_scenarios, load};
use pyo3::prelude::*;
use serde_json::{Value, json};

use crate::errors;
use crate::runs::{choice, overrides};

/// The embedded scenarios: `(name, command, is_default, summary)` each.
#[pyfunction]
pub fn scenarios() -> Vec<(String, String, bool, String)> {
    embedded_scenarios()
        .iter()
        .map(|s| {
            (
                s.name.to_string(),
                s.command.to_string(),
                s.default,
                s.summary().to_string(),
            )
        })
        .collect()
}

/// The TOML text of the embedded scenario `name` (what `marsnet scenarios show NAME` prints).
#[pyfunction]
pub fn scenario_text(name: &str) -> PyResult<String> {
    Ok(embedded(name)
        .map_err(|e| errors::scenario(&e))?
        .text
        .to_string())
}

/// Load a scenario of `command` (`target`, `tcm`, `link`) as a run would, and return
/// `(json, toml)`: the fully resolved scenario (defaults, file, overrides) as JSON and as the
/// TOML a run writes into config.toml.
#[pyfunction]
#[pyo3(signature = (command=None, scenario=None, config=None, sets=Vec::new()))]
pub fn scenario_resolved(
    command: Option<String>,
    scenario: Option<String>,
    config: Option<PathBuf>,
    sets: Vec<String>,
) -> PyResult<(String, String)> {
    let command = match (&command, &scenario, &config) {
        (Some(c), _, _) => c.clone(),
        (None, Some(name), _) => embedded(name)
            .map_err(|e| errors::scenario(&e))?
            .command
            .to_string(),
        (None, None, Some(_)) => {
            return Err(errors::ScenarioError::new_err(
                "a scenario file needs its command: command=\"target\", \"tcm\" or \"link\"",
            ));
        }
        (None, None, None) => {
            return Err(errors::ScenarioError::new_err(
                "name a scenario (an embedded name, or config= a file and command=)",
            ));
        }
    };
    let source = choice(scenario, config)?
        .source(&command)
        .map_err(|e| errors::scenario(&e))?;
    struct Resolve(Source, Vec<Override>);
    impl Visit for Resolve {
        type Output = PyResult<(String, String)>;
        fn visit<S: Study + Send + 'static>(self, _: S) -> Self::Output {
            let loaded = load::<S::Scenario>(&self.0, &self.1).map_err(|e| errors::scenario(&e))?;
            let json = serde_json::to_string(&loaded.scenario).map_err(|e| errors::analysis(&e))?;
            Ok((json, loaded.resolved_toml))
        }
    }
    // Every subcommand of a command takes the same scenario type: its design's will do.
    with_study(
        &format!("{command} design"),
        Resolve(source, overrides(&sets)?),
    )
    .map_err(|e| errors::engine(&e))?
}

/// A `target` scenario (embedded, a file or the default cerberus-network) with overrides.
fn target_scenario(
    scenario: Option<String>,
    config: Option<PathBuf>,
    sets: &[String],
) -> PyResult<Loaded<TargetScenario>> {
    let source = choice(scenario, config)?
        .source("target")
        .map_err(|e| errors::scenario(&e))?;
    load::<TargetScenario>(&source, &overrides(sets)?).map_err(|e| errors::scenario(&e))
}

/// The density (kg/m³) at each geometric altitude (m above the reference sphere) of the
/// atmosphere a `target` scenario flies through (its `[atmosphere]` table).
#[pyfunction]
#[pyo3(signature = (altitudes_m, scenario=None, config=None, sets=Vec::new()))]
pub fn density(
    altitudes_m: Vec<f64>,
    scenario: Option<String>,
    config: Option<PathBuf>,
    sets: Vec<String>,
) -> PyResult<Vec<f64>> {
    let sc = target_scenario(scenario, config, &sets)?.scenario;
    let models = sc
        .models()
        .map_err(|e| errors::while_doing("building the models", &e, true))?;
    altitudes_m
        .iter()
        .map(|&h| {
            models
                .atmosphere
                .density_kg_m3(h)
                .map_err(|e| errors::while_doing(&format!("density at altitude {h} m"), &e, false))
        })
        .collect()
}

/// One probe of a `target` scenario flown from its `[entry]` state (t = 0) to the surface with
/// the design tolerances, as `marsnet target design` flies its central trajectory. Returns
/// `(outcome_json, samples)`: the outcome (impact time, site, ground track, skips, entry loads;
/// or the miss) and, at every accepted integration step, `[t_s, altitude_m, speed_m_s,
/// fpa_deg, lat_deg, lon_deg]` (planet-relative).
#[pyfunction]
#[pyo3(signature = (scenario=None, config=None, sets=Vec::new()))]
pub fn fly_probe(
    py: Python<'_>,
    scenario: Option<String>,
    config: Option<PathBuf>,
    sets: Vec<String>,
) -> PyResult<(String, Vec<[f64; 6]>)> {
    let sc = target_scenario(scenario, config, &sets)?.scenario;
    py.detach(|| fly(&sc))
}

fn sample(
    body: &marsnet_dynamics::body::Body,
    t_s: f64,
    x: &marsnet_dynamics::CartesianState,
) -> [f64; 6] {
    let (r_f, v_f) = inertial_to_fixed(body, t_s, x);
    let p = PlanetRelative::from_fixed(body, &r_f, &v_f);
    [
        t_s,
        p.altitude_m,
        p.speed_m_s,
        p.fpa_rad.to_degrees(),
        p.lat_rad.to_degrees(),
        p.lon_rad.to_degrees(),
    ]
}

fn loads_json(l: &FlightLoads) -> Value {
    let map: serde_json::Map<String, Value> = FlightLoads::COLUMNS
        .iter()
        .zip(l.values())
        .map(|((name, unit), v)| (format!("{name}_{unit}"), json!(v)))
        .collect();
    Value::Object(map)
}

fn fly(sc: &TargetScenario) -> PyResult<(String, Vec<[f64; 6]>)> {
    let models = sc
        .models()
        .map_err(|e| errors::while_doing("building the models", &e, true))?;
    let tol = sc.design.tolerances(&models.tolerances);
    let d = Delivery::new(&models).with_tolerances(tol);
    let x0 = d.entry_state();
    let outcome = d
        .fly(0.0, x0)
        .map_err(|e| errors::while_doing("flying the probe", &e, false))?;
    let eom = marsnet_dynamics::eom::CartesianEom {
        body: models.body,
        vehicle: models.probe,
        atmosphere: models.atmosphere.as_ref(),
    };
    let mut samples = vec![sample(&models.body, 0.0, &x0)];
    fly_to_surface_with(&eom, 0.0, x0, models.max_flight_s, &tol, |seg| {
        let t = seg.t_end();
        samples.push(sample(&models.body, t, &seg.eval(t)));
    })
    .map_err(|e| errors::while_doing("sampling the probe's flight", &e, false))?;
    let out = match outcome {
        Outcome::Landed {
            t_s,
            site,
            ground_track_rad,
            skips,
            loads,
        } => json!({
            "landed": true,
            "impact_s": t_s,
            "lat_deg": site.lat_deg(),
            "lon_deg": site.lon_deg(),
            "ground_track_deg": ground_track_rad.to_degrees(),
            "skips": skips,
            "loads": loads_json(&loads),
        }),
        Outcome::Missed {
            periapsis_altitude_m,
        } => json!({"landed": false, "periapsis_altitude_m": periapsis_altitude_m}),
    };
    Ok((out.to_string(), samples))
}

/// The link equation term by term ([`LinkParams::evaluate`]) at each `(range_m, g_tx_dbic,
/// g_rx_dbic, t_since_entry_s)`; `params_json` holds the link parameters (any left out take
/// their defaults; an unknown key is refused). Returns the terms as JSON, one object a point.
#[pyfunction]
pub fn link_budget(
    range_m: Vec<f64>,
    g_tx_dbic: Vec<f64>,
    g_rx_dbic: Vec<f64>,
    t_since_entry_s: Vec<f64>,
    params_json: &str,
) -> PyResult<String> {
    let params: LinkParams = serde_json::from_str(params_json)
        .map_err(|e| errors::ScenarioError::new_err(format!("link parameters: {e}")))?;
    let n = range_m.len();
    if [g_tx_dbic.len(), g_rx_dbic.len(), t_since_entry_s.len()] != [n; 3] {
        return Err(errors::ScenarioError::new_err(
            "range_m, g_tx_dbic, g_rx_dbic and t_since_entry_s must have one length",
        ));
    }
    let terms: Vec<_> = (0..n)
        .map(|i| params.evaluate(range_m[i], g_tx_dbic[i], g_rx_dbic[i], t_since_entry_s[i]))
        .collect();
    serde_json::to_string(&terms).map_err(|e| errors::analysis(&e))
}

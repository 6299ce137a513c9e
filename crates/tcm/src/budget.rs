//! `tcm budget`: the mission TCM ΔV budget (Raofi 2007, Table 7, "TCM Total ΔV Budget").
//!
//! # Model
//!
//! Per trajectory (a column of Table 7: Open, Day 16, Close) the budget adds to the current
//! best estimate of the mission-total ΔV99 (`tcm mc` of the trajectory) the line items that the
//! paper carries on top of it, each computed as the ΔV99 of a variant of the same Monte Carlo
//! (the same samples: same seed, so the differences are not sampling noise):
//!
//! * **landing-site retargeting within the selected region** at the first TCM (`budget.retarget`,
//!   default the corner of the ±3.5° latitude, ±10° longitude region: +3.5°, +10°): ΔV99 of the
//!   run that flies the retargeting ([`crate::retarget::mc_case`]) minus the base ΔV99;
//! * **the final TCM delayed** (`budget.delayed_tcm`, default the last, moved to
//!   `budget.delayed_time`: TCM-6 at E−6 h, "TCM-6X instead of TCM-6"): the delayed run's
//!   ΔV99 minus the base;
//! * **mission design margin** (`budget.design_margin_m_s`, a number: Phoenix kept none).
//!
//! A line item is a cost: a variant that happens to need less ΔV99 than the base (it can, at
//! the 99th percentile) adds 0, and its signed difference is reported beside. Total ΔV99 =
//! CBE + items; margin = allocation (`mc.dv_allocation_m_s`, 56 m/s) − total. The mission
//! requirement is the most demanding trajectory's total ("based on the most demanding 99
//! percentile ΔV estimate across the launch period").

use std::path::Path;

use marsnet_dynamics::ephemeris::TabulatedEphemeris;
use marsnet_dynamics::time::format_utc;
use marsnet_scenario::{Override, Source, load};
use marsnet_stats::ProgressOptions;
use serde::Serialize;

use crate::design::{self, Scope};
use crate::mc;
use crate::scenario::{BudgetConfig, TcmScenario};

/// Why a budget could not be formed.
#[derive(Debug, thiserror::Error)]
pub enum BudgetError {
    /// A trajectory could not be loaded.
    #[error("trajectory `{name}`")]
    Load {
        /// The trajectory.
        name: String,
        /// Why.
        #[source]
        source: marsnet_scenario::ScenarioError,
    },
    /// The budget's items could not be written as overrides of a trajectory (a bug).
    #[error("trajectory `{name}`: the budget's items as --set overrides: {cause}")]
    Items {
        /// The trajectory.
        name: String,
        /// Why.
        cause: String,
    },
    /// A trajectory's ephemeris could not be set up.
    #[error("trajectory `{name}`: the ephemeris")]
    Ephemeris {
        /// The trajectory.
        name: String,
        /// Why.
        #[source]
        source: design::DesignError,
    },
    /// One of a trajectory's runs (design, retargeting, Monte Carlo) failed.
    #[error("trajectory `{name}`, {what}: {cause}")]
    Run {
        /// The trajectory.
        name: String,
        /// Which run.
        what: String,
        /// Why, with its cause chain.
        cause: String,
    },
    /// The run was interrupted.
    #[error("interrupted")]
    Interrupted,
}

/// One added line item of a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineItem {
    /// What the variant does, e.g. `TCM-6 at E-6h`.
    pub what: String,
    /// The variant's mission-total ΔV99, m/s.
    pub variant_dv99_m_s: f64,
    /// Variant − base ΔV99 (may be negative), m/s.
    pub difference_m_s: f64,
    /// The budgeted cost, max(0, difference), m/s.
    pub cost_m_s: f64,
}

/// One column of Table 7.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    /// The trajectory (scenario name or file).
    pub trajectory: String,
    /// Launch epoch, UTC.
    pub launch_utc: String,
    /// Atmospheric entry epoch of the nominal, UTC.
    pub entry_utc: String,
    /// The first TCM's time, e.g. `L+10d`.
    pub first_tcm_time: String,
    /// Samples of each Monte Carlo.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Current best estimate: the mission-total ΔV99 of `tcm mc`, m/s.
    pub cbe_dv99_m_s: f64,
    /// Landing-site retargeting within the region (absent when `budget.retarget.tcm` is empty).
    pub retarget: Option<LineItem>,
    /// The final TCM delayed (absent when `budget.delayed_tcm` is empty).
    pub delayed: Option<LineItem>,
    /// Mission design margin, m/s.
    pub design_margin_m_s: f64,
    /// CBE + line items, m/s.
    pub total_dv99_m_s: f64,
    /// The allocation, m/s.
    pub allocation_m_s: f64,
    /// Allocation − total, m/s.
    pub margin_m_s: f64,
}

/// `tcm budget`'s results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BudgetResults {
    /// One column per trajectory.
    pub trajectories: Vec<Column>,
    /// The most demanding trajectory.
    pub requirement_trajectory: String,
    /// Its total ΔV99: the mission requirement, m/s.
    pub requirement_dv99_m_s: f64,
    /// The allocation (this scenario's `mc.dv_allocation_m_s`), m/s.
    pub allocation_m_s: f64,
    /// Allocation − requirement: the worst-case margin, m/s.
    pub margin_m_s: f64,
}

/// The trajectories of `sc`'s budget: `sc` itself (named `own_name`) when the list is empty,
/// else each listed embedded scenario or file, with `sc`'s budget items.
///
/// # Errors
/// [`BudgetError::Load`] for a trajectory that cannot be read or is invalid (including a
/// budget item that names a TCM its schedule lacks).
pub fn trajectories(
    sc: &TcmScenario,
    own_name: &str,
) -> Result<Vec<(String, TcmScenario)>, BudgetError> {
    if sc.budget.trajectories.is_empty() {
        return Ok(vec![(own_name.to_string(), sc.clone())]);
    }
    sc.budget
        .trajectories
        .iter()
        .map(|t| {
            let err = |source| BudgetError::Load {
                name: t.clone(),
                source,
            };
            let source = if marsnet_scenario::embedded(t).is_ok() {
                Source::embedded(t, "tcm")
            } else {
                Source::from_path(Path::new(t))
            }
            .map_err(err)?;
            // The budget's items apply to every trajectory (and are validated on its schedule).
            let items = BudgetConfig {
                trajectories: Vec::new(),
                ..sc.budget.clone()
            };
            let set = budget_overrides(&items).map_err(|cause| BudgetError::Items {
                name: t.clone(),
                cause,
            })?;
            let loaded = load::<TcmScenario>(&source, &set).map_err(err)?;
            Ok((t.clone(), loaded.scenario))
        })
        .collect()
}

/// `--set` overrides that give a trajectory the budget items `b`.
fn budget_overrides(b: &BudgetConfig) -> Result<Vec<Override>, String> {
    let r = &b.retarget;
    let mut retarget = format!(
        "budget.retarget={{tcm=\"{}\", delta_lat_deg={:?}, delta_lon_deg={:?}",
        r.tcm, r.delta_lat_deg, r.delta_lon_deg
    );
    if let Some(lat) = r.lat_deg {
        retarget.push_str(&format!(", lat_deg={lat:?}"));
    }
    if let Some(lon) = r.lon_deg {
        retarget.push_str(&format!(", lon_deg={lon:?}"));
    }
    retarget.push('}');
    [
        retarget,
        format!("budget.delayed_tcm=\"{}\"", b.delayed_tcm),
        format!("budget.delayed_time=\"{}\"", b.delayed_time),
        format!("budget.design_margin_m_s={:?}", b.design_margin_m_s),
    ]
    .iter()
    .map(|s| s.parse::<Override>().map_err(|e| format!("`{s}`: {e}")))
    .collect()
}

/// The mission-total ΔV99 of `sc` (design, its `[mc.retarget]`, all samples), and the nominal's
/// entry epoch (TDB s).
fn dv99(
    sc: &TcmScenario,
    eph: &TabulatedEphemeris,
    (launch, arrival): (f64, f64),
) -> Result<(f64, f64), String> {
    let mut d = design::run_with(sc, eph, launch, arrival, Scope::MonteCarlo)
        .map_err(|e| crate::edl::error_chain(&e))?;
    d.mc_retarget =
        crate::retarget::mc_case(sc, eph, &d).map_err(|e| crate::edl::error_chain(&e))?;
    let trials: Vec<u64> = (0..sc.mc.samples as u64).collect();
    let quiet = ProgressOptions {
        enabled: false,
        label: String::new(),
    };
    let run = mc::run(sc, &d, &trials, &quiet).map_err(|e| crate::edl::error_chain(&e))?;
    Ok((run.results.total_dv_m_s.p99, d.nominal.entry_tdb_s))
}

/// The column of one trajectory; `cancelled` is polled between its Monte Carlo runs.
///
/// # Errors
/// [`BudgetError`] naming the trajectory and the run that failed.
pub fn column(
    name: &str,
    sc: &TcmScenario,
    cancelled: &dyn Fn() -> bool,
) -> Result<Column, BudgetError> {
    let fail = |what: &str, cause: String| BudgetError::Run {
        name: name.to_string(),
        what: what.to_string(),
        cause,
    };
    let (eph, launch, arrival) = design::ephemeris(sc).map_err(|e| BudgetError::Ephemeris {
        name: name.to_string(),
        source: e,
    })?;
    let b = &sc.budget;
    let (cbe, entry) = dv99(sc, &eph, (launch, arrival)).map_err(|e| fail("the base run", e))?;
    let item = |what: String, variant: f64| LineItem {
        what,
        variant_dv99_m_s: variant,
        difference_m_s: variant - cbe,
        cost_m_s: (variant - cbe).max(0.0),
    };
    let retarget = if b.retarget.is_off() {
        None
    } else {
        if cancelled() {
            return Err(BudgetError::Interrupted);
        }
        let mut v = sc.clone();
        v.mc.retarget = b.retarget.clone();
        v.mc.retarget.tcm = BudgetConfig::tcm_name(&b.retarget.tcm, &sc.tcms);
        let r = &v.mc.retarget;
        let what = match (r.lat_deg, r.lon_deg) {
            (None, None) => format!(
                "site moved {:+} deg latitude, {:+} deg longitude at {}",
                r.delta_lat_deg, r.delta_lon_deg, r.tcm
            ),
            _ => format!("site retargeted at {}", r.tcm),
        };
        let (dv, _) =
            dv99(&v, &eph, (launch, arrival)).map_err(|e| fail("the retargeting run", e))?;
        Some(item(what, dv))
    };
    let delayed = if b.delayed_tcm.is_empty() {
        None
    } else {
        if cancelled() {
            return Err(BudgetError::Interrupted);
        }
        let mut v = sc.clone();
        let name = BudgetConfig::tcm_name(&b.delayed_tcm, &sc.tcms);
        let t = v
            .tcms
            .iter_mut()
            .find(|t| t.name == name)
            .ok_or_else(|| fail("the delayed run", format!("no TCM named `{name}`")))?;
        t.time = b.delayed_time.clone();
        let what = format!("{name} at {}", b.delayed_time);
        let (dv, _) = dv99(&v, &eph, (launch, arrival)).map_err(|e| fail("the delayed run", e))?;
        Some(item(what, dv))
    };
    let total = cbe
        + retarget.as_ref().map_or(0.0, |i| i.cost_m_s)
        + delayed.as_ref().map_or(0.0, |i| i.cost_m_s)
        + b.design_margin_m_s;
    Ok(Column {
        trajectory: name.to_string(),
        launch_utc: format_utc(launch),
        entry_utc: format_utc(entry),
        first_tcm_time: sc.tcms.first().map(|t| t.time.clone()).unwrap_or_default(),
        samples: sc.mc.samples,
        seed: sc.mc.seed,
        cbe_dv99_m_s: cbe,
        retarget,
        delayed,
        design_margin_m_s: b.design_margin_m_s,
        total_dv99_m_s: total,
        allocation_m_s: sc.mc.dv_allocation_m_s,
        margin_m_s: sc.mc.dv_allocation_m_s - total,
    })
}

/// The results from the columns, against `allocation_m_s`.
pub fn results(columns: Vec<Column>, allocation_m_s: f64) -> BudgetResults {
    let worst = columns
        .iter()
        .max_by(|a, b| a.total_dv99_m_s.total_cmp(&b.total_dv99_m_s));
    let (name, total) = worst.map_or((String::new(), f64::NAN), |c| {
        (c.trajectory.clone(), c.total_dv99_m_s)
    });
    BudgetResults {
        requirement_trajectory: name,
        requirement_dv99_m_s: total,
        allocation_m_s,
        margin_m_s: allocation_m_s - total,
        trajectories: columns,
    }
}

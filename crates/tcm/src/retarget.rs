//! Landing-site retargeting: the deterministic ΔV at a TCM that moves the aimpoint from the
//! nominal's landing site to another (Raofi 2007, "ΔV Cost to Retarget Landing Site After
//! Launch", Figs. 9–11: the building block of the retargeting trades).
//!
//! # Method
//!
//! * x_k: the nominal's state at TCM k (epoch t_k); y* = (B·R, B·T, t_p) the nominal's targets.
//! * The new site's targets y(x) are those of [`crate::nominal::SiteGoal`] on the B-plane of the
//!   current approach (the same chain as a site aimpoint of the nominal: asymptote → aimpoint θ
//!   and entry epoch t_E (epoch free, γ_E held at the nominal's) or γ_E (epoch fixed) → EDL),
//!   re-solved at every Newton iterate, warm-started from the nominal's aimpoint.
//! * Linear estimate: Δy = y_site(B-plane of the nominal) − y*, Δv_lin = K_k⁻¹ Δy (the guidance
//!   law Δv = −K⁻¹(y − y_target) with y = y*), K_k the TCM's plain B-plane partials.
//! * The site's aimpoint moves with the approach (Ŝ, v∞): G = ∂y_site/∂x(t_eval) by central
//!   differences of the site solve ([`SiteGoal::jacobian`]) gives the site partials
//!   K_site = (M − G) Φ(t_eval, t_k)[:, v] and the site-aware estimate Δv_site = K_site⁻¹ Δy.
//!   The difference matters late: at E−5 d one second of entry time costs ~0.06 m/s, and
//!   1 m/s turns Ŝ enough to move the solved entry epoch by ~16 s, so K alone overestimates
//!   a time-dominated retargeting by ~50 % there (E−45 d: ~1.6 %).
//! * Nonlinear: Newton on the velocity at t_k ([`Shooter::correct_moving_goal`] with G, three
//!   targets, the scenario's tolerances) from x_k + Δv_site; ΔV = the total velocity change
//!   from x_k.

use marsnet_dynamics::arrival::{EpochMode, SiteOptions};
use marsnet_dynamics::ephemeris::Ephemeris;
use marsnet_dynamics::sphere::LatLon;
use nalgebra::{Vector3, Vector6};

use crate::design::{DesignError, Retarget, TcmDesign, mu_m3_s2};
use crate::edl::Edl;
use crate::nominal::{SITE_TOLERANCE_M, Shooter, SiteGoal, SiteWarm, velocity_correction};
use crate::scenario::{AngleChoice, ArrivalEvent, Targets, TcmScenario};

/// The entry-epoch mode of retargeting in `sc`: the site aimpoint's, or free.
pub fn epoch_mode(sc: &TcmScenario) -> EpochMode {
    match sc.aimpoint.angle() {
        AngleChoice::Site(_, epoch) => epoch,
        _ => EpochMode::Free,
    }
}

/// The deterministic ΔV at TCM `tcm` (schedule index) of `d` that moves the aimpoint to the site
/// `lat_deg`, `lon_deg` (module docs), with the entry epoch `epoch`.
///
/// # Errors
/// [`DesignError::Scenario`] for a TCM index outside the schedule; [`DesignError::Nominal`]
/// when no aimpoint of an iterate lands on the site or the correction does not converge;
/// [`DesignError::Edl`] when the EDL cannot be set up.
pub fn retarget(
    sc: &TcmScenario,
    eph: &dyn Ephemeris,
    d: &TcmDesign,
    tcm: usize,
    site: LatLon,
    epoch: EpochMode,
) -> Result<Retarget, DesignError> {
    let m = d.tcms.get(tcm).ok_or_else(|| {
        DesignError::Scenario(format!(
            "retarget: TCM index {tcm} is outside the schedule ({} TCMs)",
            d.tcms.len()
        ))
    })?;
    let edl = Edl::new(sc)?;
    let lander = edl.lander();
    let n = &d.nominal;
    let mut goal = SiteGoal {
        lander: &lander,
        lat_deg: site.lat_deg(),
        lon_deg: site.lon_rad.to_degrees(),
        epoch,
        entry_fpa_rad: n.entry_fpa_target_rad,
        arrival_tdb_s: sc.arrival_tdb_s()?,
        arrival_is_tca: sc.trajectory.arrival_event == ArrivalEvent::Tca,
        earliest_entry_tdb_s: n.t_eval_tdb_s,
        options: SiteOptions {
            tolerance_m: SITE_TOLERANCE_M,
            ..SiteOptions::default()
        },
        warm: Some(SiteWarm {
            angle_rad: d.aimpoint_angle_rad,
            entry_tdb_s: n.entry_tdb_s,
            entry_fpa_rad: n.entry_fpa_target_rad,
        }),
        last: None,
    };
    let singular = || DesignError::Numerical(format!("K of {} is singular", m.name));
    let shooter = Shooter::new(eph, mu_m3_s2(sc));
    let x_eval = shooter.propagate(m.epoch_tdb_s, &m.state, n.t_eval_tdb_s)?;
    let g = goal.jacobian(&shooter, n.t_eval_tdb_s, &x_eval)?;
    let offset = goal.targets(&n.bplane)? - n.target;
    let linear = velocity_correction(&m.k, &(-offset), Targets::Three).ok_or_else(singular)?;
    let k_site = (d.m - g) * m.phi_to_eval.fixed_view::<6, 3>(0, 3);
    let linear_site =
        velocity_correction(&k_site, &(-offset), Targets::Three).ok_or_else(singular)?;
    let v = |dv: &Vector3<f64>| Vector6::new(0.0, 0.0, 0.0, dv.x, dv.y, dv.z);
    let c = shooter.correct_moving_goal(
        m.epoch_tdb_s,
        &(m.state + v(&linear_site)),
        n.t_eval_tdb_s,
        Targets::Three,
        (sc.trajectory.tol_b_m, sc.trajectory.tol_t_s),
        Some(&g),
        |bp| goal.targets(bp),
    )?;
    let solution = goal
        .last
        .ok_or_else(|| DesignError::Numerical("retarget: no site solution".into()))?;
    Ok(Retarget {
        tcm: m.name.clone(),
        tcm_epoch_tdb_s: m.epoch_tdb_s,
        site,
        epoch,
        dv_m_s: c.dv_m_s + linear_site,
        linear_dv_m_s: linear,
        linear_site_dv_m_s: linear_site,
        offset,
        target: c.target,
        solution,
        iterations: c.iterations,
    })
}

/// The retargeting `tcm mc` flies (`[mc.retarget]`) on `d`: `None` when off. The new site is
/// relative to the nominal's landing site (its site aimpoint, or where the nominal lands).
///
/// # Errors
/// [`DesignError::Scenario`] for an unknown TCM or a nominal that lands nowhere (no base for
/// the deltas), and [`retarget`]'s errors.
pub fn mc_case(
    sc: &TcmScenario,
    eph: &dyn Ephemeris,
    d: &TcmDesign,
) -> Result<Option<Retarget>, DesignError> {
    let r = &sc.mc.retarget;
    if r.is_off() {
        return Ok(None);
    }
    let k = d.tcms.iter().position(|t| t.name == r.tcm).ok_or_else(|| {
        DesignError::Scenario(format!(
            "mc.retarget.tcm: no TCM named `{}` in the schedule",
            r.tcm
        ))
    })?;
    let base = d
        .landing
        .site
        .or_else(|| d.landing.flight.as_ref().ok().map(|f| f.touchdown))
        .ok_or_else(|| {
            DesignError::Scenario(
                "mc.retarget: the nominal does not land, so it has no site to retarget from".into(),
            )
        })?;
    let (lat, lon) = r.site_deg(base.lat_deg(), base.lon_rad.to_degrees());
    if !(-90.0..=90.0).contains(&lat) {
        return Err(DesignError::Scenario(format!(
            "mc.retarget: the new latitude {lat:.3} deg (the nominal's plus delta_lat_deg) is not within [-90, 90]"
        )));
    }
    retarget(sc, eph, d, k, LatLon::from_deg(lat, lon), epoch_mode(sc)).map(Some)
}

/// The scenario's `[[retarget]]` cases on `d` (each its own result: one unreachable site does
/// not fail the design).
pub fn cases(
    sc: &TcmScenario,
    eph: &dyn Ephemeris,
    d: &TcmDesign,
) -> Vec<Result<Retarget, String>> {
    let epoch = epoch_mode(sc);
    sc.retargets
        .iter()
        .map(|r| {
            let k = d
                .tcms
                .iter()
                .position(|t| t.name == r.tcm)
                .ok_or_else(|| format!("retarget: no TCM named `{}` in the schedule", r.tcm))?;
            let site = LatLon::from_deg(r.lat_deg, r.lon_deg);
            retarget(sc, eph, d, k, site, epoch).map_err(|e| crate::edl::error_chain(&e))
        })
        .collect()
}

//! `tcm design`: the nominal, the target-space partials of every TCM, the planetary-protection
//! bias and the injection figure of merit (Raofi 2007; 20-tcm.md).
//!
//! * Nominal and K_k = M Φ(t_eval, t_k)[:, v] ([`crate::nominal`]); Φ(t_eval, t_k) as the
//!   product of the segment STMs between TCM epochs along the converged nominal.
//! * Launch asymptote: C3 = 2 × Earth-relative energy at the start state, DLA/RLA the
//!   declination and right ascension (ICRF) of the outgoing asymptote of that Earth-relative
//!   hyperbola.
//! * Biased aimpoint (Table 5): y_b = (B·R_b, B·T_b, TCA + ΔTCA). Its impact probability is the
//!   mass of the injection B-plane Gaussian (Table 4: semi-axes, angle θ from T̂ toward R̂),
//!   centred at the bias point, inside the impact circle B_imp = r √(1 + 2μ/(r v∞²)),
//!   r = R + 100 km, with the nominal's v∞ — a quadrature ([`gaussian_disc_probability`]).
//!   The deterministic bias-removal ΔV at TCM-1 is computed both ways:
//!   - nonlinear: the biased trajectory is designed by differential correction (start velocity,
//!     three targets, evaluated ΔTCA after the nominal's evaluation epoch), then Newton on the
//!     velocity at TCM-1 returns it to the aimpoint (three targets, or two with the time free);
//!   - linear: |K₁⁻¹ Δy| and the minimum norm |K₂ᵀ(K₂K₂ᵀ)⁻¹ Δy₁,₂| with Δy = y_b − y*.
//! * Aimpoint selection (Raofi, "Injection Aimpoint Biasing"): the points b of the B-plane whose
//!   impact probability under the injection ellipse centred at b equals the selection
//!   probability (0.8e-4 for 20 % margin on the 1e-4 requirement) — for each direction ψ from
//!   Mars's centre, a Brent root of P(ρ(cos ψ, sin ψ)) − P* in ρ — and among them the one with
//!   the least linear removal cost |K⁺(b − B*)| at TCM-1 with the encounter time free (the
//!   paper: "the encounter time is a free variable"). For the selected point the biased
//!   trajectory (two targets) and its nonlinear two-target removal are designed as above.
//!   The paper's statistical step (ΔV99 of candidates by Monte Carlo) needs the Monte Carlo,
//!   which needs this design: it is [`crate::selection`], above both.
//! * FOM (20-tcm.md "Statistical model" 1): P_B the Table 4 ellipse as a covariance of
//!   (B·R, B·T); K the 2 × 3 B·R/B·T rows of K₁; P_v = K⁺ P_B K⁺ᵀ + σ_nc² n̂n̂ᵀ with
//!   K⁺ = Kᵀ(KKᵀ)⁻¹ and n̂ the null direction of K; FOM = √trace P_v; the implied
//!   σ_LTOF = √(k_t P_v k_tᵀ) with k_t the time row of K₁ (Table 4 lists 4.255 d for Open).
//! * With a user injection covariance P0 (6 × 6 at the start state) instead of the ellipse:
//!   P_y = M Φ(t_eval, t0) P0 Φᵀ Mᵀ; P_B its B-plane block (the Table 4 ellipse it implies);
//!   FOM = √trace(K₁⁻¹ P_y K₁⁻ᵀ), σ_LTOF = √P_y[t, t].
//! * The 180° transfer-angle epoch (Table 4): where the spacecraft is opposite Mars's arrival
//!   position, (r × r_M(t_a))·ĥ changes sign with r·r_M(t_a) < 0.
//! * Landing ([`Landing`], [`crate::edl`]): for every aimpoint mode, the scenario's EDL vehicle
//!   is flown from the entry state of the *achieved* aimpoint (the converged nominal's B·R, B·T
//!   at the evaluation epoch, entry at t_p minus the two-body time from the entry radius), so
//!   an entry-latitude or angle aimpoint reports the site it lands on, and a site aimpoint the
//!   miss of the round trip site → aimpoint → EDL.

use marsnet_dynamics::arrival::{EpochMode, SiteSolution};
use marsnet_dynamics::bplane::{entry_fpa_rad, impact_radius_m, outgoing_asymptote_unit};
use marsnet_dynamics::ephemeris::{
    Body, Ephemeris, SpkEphemeris, TabulatedEphemeris, Vsop87Ephemeris,
};
use marsnet_dynamics::lambert::c3_dla_rla;
use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_stats::gaussian_disc_probability;
use nalgebra::{Matrix2, Matrix3, Matrix3x6, Matrix6, RowVector6, Vector2, Vector3, Vector6};

use crate::edl::{Edl, EdlError, Flight, fly};
use crate::nominal::{
    AimpointAngle, Nominal, NominalError, NominalProblem, Shooter, critical_plane,
    design as design_nominal, velocity_correction,
};
use crate::scenario::{AngleChoice, ArrivalEvent, RelativeTime, Targets, TcmScenario};

/// Why `tcm design` failed.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// A scenario value that validation should have caught.
    #[error("scenario: {0}")]
    Scenario(String),
    /// A launch or arrival epoch that is not a UTC epoch.
    #[error("scenario")]
    Epoch(#[from] marsnet_dynamics::time::TimeError),
    /// A TCM time that is not `L±…`/`E±…`.
    #[error("scenario")]
    TcmTime(#[from] crate::scenario::TcmTimeError),
    /// Ephemeris set-up.
    #[error("ephemeris")]
    Ephemeris(#[from] marsnet_dynamics::ephemeris::EphemerisError),
    /// The nominal or a correction failed.
    #[error("trajectory design")]
    Nominal(#[from] NominalError),
    /// The EDL could not be set up.
    #[error("EDL")]
    Edl(#[from] EdlError),
    /// A linear-algebra or probability step failed.
    #[error("{0}")]
    Numerical(String),
}

/// One TCM's partials along the nominal.
#[derive(Debug, Clone, PartialEq)]
pub struct TcmPartials {
    /// Name.
    pub name: String,
    /// Epoch, TDB s.
    pub epoch_tdb_s: f64,
    /// Nominal state at the epoch (heliocentric ICRF).
    pub state: Vector6<f64>,
    /// Φ(t_eval, t_k).
    pub phi_to_eval: Matrix6<f64>,
    /// K_k = ∂(B·R, B·T, t_p)/∂v(t_k) (m per m/s, s per m/s).
    pub k: Matrix3<f64>,
    /// Targets of this TCM.
    pub targets: Targets,
}

/// The bias aimpoint and its removal.
#[derive(Debug, Clone, PartialEq)]
pub struct Bias {
    /// Bias aimpoint (B·R, B·T, t_p), m, m, TDB s.
    pub target: Vector3<f64>,
    /// Δy = bias − aimpoint.
    pub offset: Vector3<f64>,
    /// Impact probability of the bias point under the injection ellipse.
    pub impact_probability: f64,
    /// Impact radius used, m.
    pub impact_radius_m: f64,
    /// Nonlinear removal ΔV at TCM-1, three targets, m/s.
    pub removal_dv3_m_s: Vector3<f64>,
    /// Nonlinear removal ΔV at TCM-1, two targets (time free), m/s.
    pub removal_dv2_m_s: Vector3<f64>,
    /// Linear removal ΔV, three targets, m/s.
    pub linear_dv3_m_s: Vector3<f64>,
    /// Linear removal ΔV, two targets, m/s.
    pub linear_dv2_m_s: Vector3<f64>,
    /// C3 of the biased trajectory, m²/s².
    pub c3_m2_s2: f64,
}

/// The paper's aimpoint selection on an impact-probability contour.
#[derive(Debug, Clone, PartialEq)]
pub struct BiasSelection {
    /// Contour probability.
    pub probability: f64,
    /// Contour points (B·R, B·T), m.
    pub contour: Vec<Vector2<f64>>,
    /// Linear removal ΔV (two targets) of each contour point, m/s.
    pub linear_dv_m_s: Vec<f64>,
    /// Index of the selected (least linear ΔV) point.
    pub selected: usize,
    /// Nonlinear two-target removal ΔV of the selected point, m/s.
    pub removal_dv_m_s: f64,
    /// Impact probability of the selected point (check: = `probability`).
    pub impact_probability: f64,
    /// The statistical step (when `bias.selection_statistical_points` > 0), filled in by
    /// [`crate::selection`]; `None` from [`run_with`].
    pub statistical: Option<StatisticalSelection>,
}

/// ΔV99 of candidate aimpoints on the contour (the paper's statistical selection).
#[derive(Debug, Clone, PartialEq)]
pub struct StatisticalSelection {
    /// Contour indices evaluated.
    pub indices: Vec<usize>,
    /// Total ΔV99 of each, m/s.
    pub total_dv99_m_s: Vec<f64>,
    /// Contour index of the least ΔV99.
    pub best: usize,
    /// Samples per candidate.
    pub samples: usize,
}

/// The nominal's landing (module docs, "Landing").
#[derive(Debug, Clone, PartialEq)]
pub struct Landing {
    /// How the aimpoint's angle was fixed.
    pub choice: AngleChoice,
    /// The site of a site aimpoint.
    pub site: Option<LatLon>,
    /// The site solve on the converged approach (site aimpoints).
    pub solution: Option<SiteSolution>,
    /// The flight from the achieved aimpoint, or why it did not land.
    pub flight: Result<Flight, String>,
    /// Touchdown distance from the site (site aimpoints), m.
    pub miss_m: Option<f64>,
}

/// A landing-site retargeting at a TCM, computed by [`crate::retarget`] (`[[retarget]]`
/// cases are filled in by [`crate::selection`]; empty from [`run_with`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Retarget {
    /// The TCM's name.
    pub tcm: String,
    /// The TCM's epoch, TDB s.
    pub tcm_epoch_tdb_s: f64,
    /// The new site.
    pub site: LatLon,
    /// Entry epoch free or fixed.
    pub epoch: EpochMode,
    /// Deterministic ΔV (nonlinear), ICRF, m/s.
    pub dv_m_s: Vector3<f64>,
    /// The linear estimate K⁻¹Δy with the TCM's B-plane partials K, m/s.
    pub linear_dv_m_s: Vector3<f64>,
    /// The linear estimate with the site partials K_site (the aimpoint's motion with the
    /// approach included; [`crate::retarget`]), m/s.
    pub linear_site_dv_m_s: Vector3<f64>,
    /// Δy: the new site's targets on the nominal approach minus the nominal's,
    /// (B·R m, B·T m, t_p s).
    pub offset: Vector3<f64>,
    /// The new targets (B·R, B·T, t_p) achieved.
    pub target: Vector3<f64>,
    /// The new site's solution on the retargeted approach.
    pub solution: SiteSolution,
    /// Differential-correction iterations.
    pub iterations: usize,
}

/// Injection figure of merit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fom {
    /// P_B in (B·R, B·T), m².
    pub p_b: Matrix2<f64>,
    /// P_v at TCM-1, (m/s)².
    pub p_v: Matrix3<f64>,
    /// √trace P_v, m/s.
    pub fom_m_s: f64,
    /// Implied σ of the time target, s.
    pub sigma_ltof_s: f64,
}

/// Everything `tcm design` computes.
#[derive(Debug, Clone, PartialEq)]
pub struct TcmDesign {
    /// The converged nominal.
    pub nominal: Nominal,
    /// Launch epoch, TDB s.
    pub launch_tdb_s: f64,
    /// C3 (pseudo-injection), m²/s².
    pub c3_m2_s2: f64,
    /// Declination of the launch asymptote, rad.
    pub dla_rad: f64,
    /// Right ascension of the launch asymptote, rad.
    pub rla_rad: f64,
    /// v∞ at Mars, m/s.
    pub vinf_arrival_m_s: f64,
    /// Achieved inertial entry flight-path angle, rad.
    pub entry_fpa_rad: f64,
    /// Entry radius, m.
    pub r_entry_m: f64,
    /// Aimpoint B-plane angle from T̂ toward R̂, rad.
    pub aimpoint_angle_rad: f64,
    /// M = ∂y/∂x at t_eval.
    pub m: Matrix3x6<f64>,
    /// ∂γ_E/∂x at t_eval.
    pub g_fpa: RowVector6<f64>,
    /// ∂v∞/∂x at t_eval.
    pub g_vinf: RowVector6<f64>,
    /// Entry-target rows: M_E = M − u ∂v∞/∂x, u = (B̂·R̂, B̂·T̂, 0) d|B*|/dv∞ with
    /// |B*| = r_E v_E cos γ_E / v∞ (so d|B*|/dv∞ = r_E cos γ_E (1/v_E − v_E/v∞²)).
    pub m_entry: Matrix3x6<f64>,
    /// TCM partials in schedule order.
    pub tcms: Vec<TcmPartials>,
    /// The planetary-protection bias.
    pub bias: Bias,
    /// The aimpoint selection (when `bias.selection_points` > 0).
    pub selection: Option<BiasSelection>,
    /// Injection FOM.
    pub fom: Fom,
    /// Φ(t_eval, t0) of the nominal.
    pub phi_eval_start: Matrix6<f64>,
    /// The nominal's start state relative to the Earth (ICRF, m, m/s).
    pub start_earth_relative: Vector6<f64>,
    /// The user's injection covariance in ICRF, SI (when given instead of the ellipse).
    pub injection_cov_icrf: Option<Matrix6<f64>>,
    /// Epoch of the 180° transfer angle, TDB s (None if not crossed).
    pub transfer_180_tdb_s: Option<f64>,
    /// Sampled nominal (TDB s, heliocentric position m), one per integration step.
    pub path: Vec<(f64, Vector3<f64>)>,
    /// The EDL flight of the nominal.
    pub landing: Landing,
    /// The `[[retarget]]` cases (or why each failed), scenario order.
    pub retargets: Vec<Result<Retarget, String>>,
    /// The retargeting `tcm mc` flies (`[mc.retarget]`; filled in by
    /// [`crate::retarget::mc_case`], `None` from [`run_with`]).
    pub mc_retarget: Option<Retarget>,
}

/// The Table 4 ellipse as a covariance of (B·R, B·T), m².
pub fn injection_covariance_rt(smaa_m: f64, smia_m: f64, theta_rad: f64) -> Matrix2<f64> {
    // In (T, R): rotate diag(a², b²) by θ (T̂ toward R̂), then swap to (R, T).
    let (s, c) = theta_rad.sin_cos();
    let rot = Matrix2::new(c, -s, s, c);
    let tr = rot * Matrix2::new(smaa_m * smaa_m, 0.0, 0.0, smia_m * smia_m) * rot.transpose();
    Matrix2::new(tr[(1, 1)], tr[(1, 0)], tr[(0, 1)], tr[(0, 0)])
}

/// The ephemeris used by `tcm`: VSOP87A, or the scenario's SPK kernel, tabulated (Hermite,
/// `trajectory.ephemeris_step_h`) over the analysis span.
pub fn ephemeris(sc: &TcmScenario) -> Result<(TabulatedEphemeris, f64, f64), DesignError> {
    let launch = sc.launch_tdb_s()?;
    let arrival = sc.arrival_tdb_s()?;
    let bodies = [Body::Earth, Body::Mars, Body::Jupiter];
    // The span the scenario's node-count check bounded.
    let (t0, t1) = sc.ephemeris_span_tdb_s(launch, arrival);
    let step = sc.trajectory.ephemeris_step_h * 3600.0;
    let table = match &sc.ephemeris.spk_file {
        None => TabulatedEphemeris::new(&Vsop87Ephemeris::new(), &bodies, t0, t1, step)?,
        Some(f) => {
            let spk = SpkEphemeris::open(std::path::Path::new(f))?;
            TabulatedEphemeris::new(&spk, &bodies, t0, t1, step)?
        }
    };
    Ok((table, launch, arrival))
}

/// μ of Sun, Earth, Mars, Jupiter in m³/s².
pub fn mu_m3_s2(sc: &TcmScenario) -> [f64; 4] {
    let c = &sc.constants;
    [
        c.mu_sun_km3_s2 * 1e9,
        c.mu_earth_km3_s2 * 1e9,
        c.mu_mars_km3_s2 * 1e9,
        c.mu_jupiter_km3_s2 * 1e9,
    ]
}

/// What to compute besides the nominal, its partials, the Table 5 bias and the FOM.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Everything `tcm design` reports, including the aimpoint selection on the contour.
    Full,
    /// What `tcm mc` needs (no aimpoint selection).
    MonteCarlo,
}

/// Run the design with a given ephemeris. The statistical step of the aimpoint selection is not
/// part of it (it runs the Monte Carlo on the design): [`crate::selection`] adds it, and runs
/// the whole `tcm design`.
pub fn run_with(
    sc: &TcmScenario,
    eph: &dyn Ephemeris,
    launch: f64,
    arrival: f64,
    scope: Scope,
) -> Result<TcmDesign, DesignError> {
    let mu = mu_m3_s2(sc);
    let mu_m = mu[2];
    let r_mars = sc.constants.mars_radius_km * 1e3;
    let r_entry = r_mars + sc.aimpoint.entry_altitude_km * 1e3;
    let bias_angle = (sc.bias.b_r_km).atan2(sc.bias.b_t_km);
    let choice = sc.aimpoint.angle();
    let edl = Edl::new(sc)?;
    let lander = edl.lander();
    let problem = NominalProblem {
        launch_tdb_s: launch,
        arrival_tdb_s: arrival,
        arrival_is_tca: sc.trajectory.arrival_event == ArrivalEvent::Tca,
        transfer: sc.trajectory.transfer,
        mu_m3_s2: mu,
        r_entry_m: r_entry,
        entry_fpa_rad: sc.aimpoint.entry_fpa_deg.to_radians(),
        angle: match choice {
            AngleChoice::Angle(th) => AimpointAngle::Angle(th.to_radians()),
            AngleChoice::EntryLatitude(lat) => AimpointAngle::EntryLatitude {
                latitude_rad: lat.to_radians(),
                prefer_angle_rad: bias_angle,
            },
            AngleChoice::Site(site, epoch) => AimpointAngle::Site {
                lat_deg: site.lat_deg,
                lon_deg: site.lon_deg,
                epoch,
            },
        },
        start_distance_m: sc.trajectory.start_distance_km * 1e3,
        eval_before_arrival_s: sc.trajectory.bplane_eval_before_entry_h * 3600.0,
        tol_b_m: sc.trajectory.tol_b_m,
        tol_t_s: sc.trajectory.tol_t_s,
    };
    let nominal = design_nominal(eph, &problem, &lander)?;
    let shooter = Shooter::new(eph, mu);
    let t_eval = nominal.t_eval_tdb_s;

    // Segment STMs between the TCM epochs, the sampled path and the 180° epoch.
    let mut epochs = Vec::with_capacity(sc.tcms.len());
    for m in &sc.tcms {
        let rt = RelativeTime::parse(&m.time)?;
        let t = rt.resolve(launch, nominal.entry_tdb_s);
        if !(t > nominal.t0_tdb_s && t < t_eval) {
            return Err(DesignError::Scenario(format!(
                "{} at {} is outside the nominal's span (start to the B-plane evaluation epoch)",
                m.name, m.time
            )));
        }
        epochs.push(t);
    }
    let mars_arrival = eph.state_icrf(Body::Mars, nominal.achieved.z)?;
    let r_arr = mars_arrival.fixed_rows::<3>(0).into_owned();
    let mut path = Vec::new();
    let mut transfer_180 = None;
    let mut h_hat: Option<Vector3<f64>> = None;
    let mut t = nominal.t0_tdb_s;
    let mut x = nominal.x0;
    let mut segment_phis = Vec::with_capacity(epochs.len() + 1);
    let mut states = Vec::with_capacity(epochs.len());
    for &t_next in epochs.iter().chain(std::iter::once(&t_eval)) {
        let (x1, phi) = shooter.propagate_stm(t, &x, t_next, |seg| {
            let y = seg.y_end();
            let r = Vector3::new(y[0], y[1], y[2]);
            let hh =
                *h_hat.get_or_insert_with(|| r.cross(&Vector3::new(y[3], y[4], y[5])).normalize());
            if let Some(&(t_prev, r_prev)) = path.last() {
                let side = |r: &Vector3<f64>| r.cross(&r_arr).dot(&hh);
                let (a, b) = (side(&r_prev), side(&r));
                if transfer_180.is_none() && a * b < 0.0 && r.dot(&r_arr) < 0.0 {
                    let f = a / (a - b);
                    transfer_180 = Some(t_prev + f * (seg.t_end() - t_prev));
                }
            }
            path.push((seg.t_end(), r));
        })?;
        segment_phis.push(phi);
        if t_next < t_eval {
            states.push(x1);
        }
        t = t_next;
        x = x1;
    }
    let x_eval = x;
    let m = shooter.target_jacobian(t_eval, &x_eval)?;
    let g_fpa = shooter.fpa_gradient(t_eval, &x_eval, r_entry)?;
    let g_vinf = shooter.vinf_gradient(t_eval, &x_eval)?;
    let m_entry = {
        let v = nominal.bplane.vinf_m_s;
        let v_e = (v * v + 2.0 * mu_m / r_entry).sqrt();
        let db_dv = r_entry * nominal.entry_fpa_target_rad.cos() * (1.0 / v_e - v_e / (v * v));
        let b = Vector2::new(nominal.target.x, nominal.target.y);
        let u = Vector3::new(b.x / b.norm(), b.y / b.norm(), 0.0) * db_dv;
        m - u * g_vinf
    };
    let mut tcms = Vec::with_capacity(epochs.len());
    for (k, cfg) in sc.tcms.iter().enumerate() {
        let mut phi = Matrix6::identity();
        for seg in &segment_phis[k + 1..] {
            phi = seg * phi;
        }
        let kk: Matrix3<f64> = m * phi.fixed_view::<6, 3>(0, 3);
        tcms.push(TcmPartials {
            name: cfg.name.clone(),
            epoch_tdb_s: epochs[k],
            state: states[k],
            phi_to_eval: phi,
            k: kk,
            targets: cfg.targets,
        });
    }

    // Launch asymptote.
    let e0 = eph.state_icrf(Body::Earth, nominal.t0_tdb_s)?;
    let rel = nominal.x0 - e0;
    let s_out = outgoing_asymptote_unit(mu[1], &rel).map_err(NominalError::from)?;
    let (_, dla, rla) = c3_dla_rla(&s_out);
    let vinf = nominal.bplane.vinf_m_s;
    let fpa =
        entry_fpa_rad(nominal.bplane.b_mag_m, vinf, r_entry, mu_m).map_err(NominalError::from)?;

    // FOM.
    let inj = &sc.injection;
    let first = tcms
        .first()
        .ok_or_else(|| DesignError::Scenario("no TCM in the schedule".into()))?;
    let phi_total = segment_phis
        .iter()
        .fold(Matrix6::identity(), |acc, s| s * acc);
    let (p_b, fom, injection_cov_icrf) = match &inj.covariance {
        None => {
            let p_b = injection_covariance_rt(
                inj.smaa_km * 1e3,
                inj.smia_km * 1e3,
                inj.theta_deg.to_radians(),
            );
            let fom = figure_of_merit(&first.k, &p_b, inj.noncritical_sigma_m_s)?;
            (p_b, fom, None)
        }
        Some(c) => {
            let p0 = c.icrf_si(&rel).ok_or_else(|| {
                DesignError::Scenario("injection.covariance: malformed or degenerate".into())
            })?;
            let p_y = m * phi_total * p0 * phi_total.transpose() * m.transpose();
            let p_b = p_y.fixed_view::<2, 2>(0, 0).into_owned();
            let ki = first
                .k
                .try_inverse()
                .ok_or_else(|| DesignError::Numerical("K of TCM-1 is singular".into()))?;
            let p_v = ki * p_y * ki.transpose();
            let fom = Fom {
                p_b,
                p_v,
                fom_m_s: p_v.trace().max(0.0).sqrt(),
                sigma_ltof_s: p_y[(2, 2)].max(0.0).sqrt(),
            };
            (p_b, fom, Some(p0))
        }
    };

    // Bias.
    let offset = Vector3::new(
        sc.bias.b_r_km * 1e3 - nominal.target.x,
        sc.bias.b_t_km * 1e3 - nominal.target.y,
        sc.bias.delta_tca_h * 3600.0,
    );
    let bias_target = nominal.target + offset;
    let b_imp = impact_radius_m(r_mars + sc.aimpoint.impact_altitude_km * 1e3, vinf, mu_m);
    let impact_probability = gaussian_disc_probability(
        &Vector2::new(bias_target.x, bias_target.y),
        &p_b,
        &Vector2::zeros(),
        b_imp,
    )
    .map_err(|e| DesignError::Numerical(format!("impact probability: {e}")))?;
    let linear_dv3 = -velocity_correction(&first.k, &offset, Targets::Three)
        .ok_or_else(|| DesignError::Numerical("K of TCM-1 is singular".into()))?;
    let linear_dv2 = -velocity_correction(&first.k, &offset, Targets::Two)
        .ok_or_else(|| DesignError::Numerical("K of TCM-1 is singular".into()))?;
    // Nonlinear: design the biased trajectory (linear first guess with K at the start state),
    // then remove the bias at TCM-1.
    let k0: Matrix3<f64> = m * phi_total.fixed_view::<6, 3>(0, 3);
    let start_guess = -velocity_correction(&k0, &offset, Targets::Three)
        .ok_or_else(|| DesignError::Numerical("K of the start state is singular".into()))?;
    // The Table 5 bias and the aimpoint selection are independent: run them side by side.
    let (bias, selection) = rayon::join(
        || -> Result<Bias, DesignError> {
            let t_eval_b = t_eval + offset.z;
            let tol_b = sc.trajectory.tol_b_m;
            let tol_t = sc.trajectory.tol_t_s;
            let biased = shooter.correct(
                nominal.t0_tdb_s,
                &(nominal.x0 + extend_v(&start_guess)),
                t_eval_b,
                Targets::Three,
                tol_b,
                tol_t,
                |_| Ok(bias_target),
            )?;
            let xb1 = shooter.propagate(nominal.t0_tdb_s, &biased.x0, first.epoch_tdb_s)?;
            let goal = nominal.target;
            let (r3, r2) = rayon::join(
                || {
                    shooter.correct(
                        first.epoch_tdb_s,
                        &(xb1 - extend_v(&linear_dv3)),
                        t_eval,
                        Targets::Three,
                        tol_b,
                        tol_t,
                        |_| Ok(goal),
                    )
                },
                || {
                    shooter.correct(
                        first.epoch_tdb_s,
                        &(xb1 - extend_v(&linear_dv2)),
                        t_eval,
                        Targets::Two,
                        tol_b,
                        tol_t,
                        |_| Ok(goal),
                    )
                },
            );
            let (r3, r2) = (r3?, r2?);
            let eb = eph.state_icrf(Body::Earth, nominal.t0_tdb_s)?;
            let relb = biased.x0 - eb;
            let c3_b = relb.fixed_rows::<3>(3).norm_squared()
                - 2.0 * mu[1] / relb.fixed_rows::<3>(0).norm();
            Ok(Bias {
                target: bias_target,
                offset,
                impact_probability,
                impact_radius_m: b_imp,
                removal_dv3_m_s: r3.dv_m_s - linear_dv3,
                removal_dv2_m_s: r2.dv_m_s - linear_dv2,
                linear_dv3_m_s: -linear_dv3,
                linear_dv2_m_s: -linear_dv2,
                c3_m2_s2: c3_b,
            })
        },
        || -> Result<Option<BiasSelection>, DesignError> {
            if sc.bias.selection_points > 0 && scope == Scope::Full {
                select_aimpoint(&shooter, &nominal, first, &k0, &p_b, b_imp, sc).map(Some)
            } else {
                Ok(None)
            }
        },
    );
    let (bias, selection) = (bias?, selection?);
    let theta = nominal.target.x.atan2(nominal.target.y);
    let landing = land(&nominal, &lander, choice);
    Ok(TcmDesign {
        selection,
        c3_m2_s2: nominal.c3_m2_s2,
        launch_tdb_s: launch,
        dla_rad: dla,
        rla_rad: rla,
        vinf_arrival_m_s: vinf,
        entry_fpa_rad: fpa,
        r_entry_m: r_entry,
        aimpoint_angle_rad: theta,
        m,
        g_fpa,
        g_vinf,
        m_entry,
        tcms,
        bias,
        fom,
        phi_eval_start: phi_total,
        start_earth_relative: rel,
        injection_cov_icrf,
        transfer_180_tdb_s: transfer_180,
        path,
        landing,
        retargets: Vec::new(),
        mc_retarget: None,
        nominal,
    })
}

/// Fly the EDL from the achieved aimpoint of `nominal` (module docs, "Landing").
fn land(
    nominal: &Nominal,
    lander: &marsnet_dynamics::arrival::BallisticLander<'_>,
    choice: AngleChoice,
) -> Landing {
    let a = &nominal.achieved;
    let flight = fly(
        lander,
        &nominal.bplane,
        a.x.hypot(a.y),
        a.x.atan2(a.y),
        nominal.entry_tdb_s,
    )
    .map_err(|e| crate::edl::error_chain(&e));
    let site = match choice {
        AngleChoice::Site(s, _) => Some(LatLon::from_deg(s.lat_deg, s.lon_deg)),
        _ => None,
    };
    let miss_m = match (&flight, site) {
        (Ok(f), Some(s)) => Some(distance_m(f.touchdown, s, lander.body.radius_m)),
        _ => None,
    };
    Landing {
        choice,
        site,
        solution: nominal.site,
        flight,
        miss_m,
    }
}

/// The site-solve mode of a landing, for reports: `free`, `fixed` or none.
pub fn site_epoch_name(choice: &AngleChoice) -> Option<&'static str> {
    match choice {
        AngleChoice::Site(_, epoch) => Some(crate::edl::epoch_name(*epoch)),
        _ => None,
    }
}

/// K of the start state's velocity, M Φ(t_eval, t0)[:, v]: the linear first guess of a biased
/// trajectory designed from the nominal's start.
pub fn start_partials(d: &TcmDesign) -> Matrix3<f64> {
    d.m * d.phi_eval_start.fixed_view::<6, 3>(0, 3)
}

fn extend_v(dv: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(0.0, 0.0, 0.0, dv.x, dv.y, dv.z)
}

/// Impact probability of an aimpoint `b` (B·R, B·T) under the injection covariance `p_b`.
fn impact_probability(
    b: &Vector2<f64>,
    p_b: &Matrix2<f64>,
    b_imp: f64,
) -> Result<f64, DesignError> {
    gaussian_disc_probability(b, p_b, &Vector2::zeros(), b_imp)
        .map_err(|e| DesignError::Numerical(format!("impact probability: {e}")))
}

/// The impact-probability contour and the least-ΔV point on it (see the module docs).
fn select_aimpoint(
    shooter: &Shooter<'_>,
    nominal: &Nominal,
    first: &TcmPartials,
    k0: &Matrix3<f64>,
    p_b: &Matrix2<f64>,
    b_imp: f64,
    sc: &TcmScenario,
) -> Result<BiasSelection, DesignError> {
    let prob = sc.bias.selection_probability;
    let n = sc.bias.selection_points;
    let p0 = impact_probability(&Vector2::zeros(), p_b, b_imp)?;
    if p0 <= prob {
        return Err(DesignError::Numerical(format!(
            "aimpoint selection: even an aimpoint at Mars's centre has impact probability {p0:.3e} <= {prob:.3e}; lower bias.selection_probability or set bias.selection_points = 0"
        )));
    }
    let rho_max = 20.0 * p_b.trace().sqrt();
    let aim = Vector2::new(nominal.target.x, nominal.target.y);
    let mut contour = Vec::with_capacity(n);
    let mut cost = Vec::with_capacity(n);
    for i in 0..n {
        let psi = std::f64::consts::TAU * i as f64 / n as f64;
        let u = Vector2::new(psi.cos(), psi.sin());
        let f = |rho: f64| impact_probability(&(u * rho), p_b, b_imp).map(|p| p - prob);
        let rho = marsnet_dynamics::roots::brent(f, 0.0, rho_max, None, 1.0, 200).map_err(|e| {
            DesignError::Numerical(format!(
                "aimpoint selection at {:.0} deg: {e}",
                psi.to_degrees()
            ))
        })?;
        let b = u * rho;
        let off = Vector3::new(b.x - aim.x, b.y - aim.y, 0.0);
        let dv = velocity_correction(&first.k, &off, Targets::Two)
            .ok_or_else(|| DesignError::Numerical("K of TCM-1 is singular".into()))?;
        contour.push(b);
        cost.push(dv.norm());
    }
    let selected = cost
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .ok_or_else(|| DesignError::Numerical("empty contour".into()))?;
    let b = contour[selected];
    let (dv2, _) = removal_for_point(shooter, nominal, first, k0, &b, sc)?;
    Ok(BiasSelection {
        probability: prob,
        impact_probability: impact_probability(&b, p_b, b_imp)?,
        contour,
        linear_dv_m_s: cost,
        selected,
        removal_dv_m_s: dv2.norm(),
        statistical: None,
    })
}

/// Nonlinear removal at TCM-1 of a biased aimpoint `b` (B·R, B·T) reached with the time free:
/// the biased trajectory (two targets from the nominal's start), then the removal back to the
/// aimpoint with two targets (time free) and with three (B·R, B·T, TCA). Returns (two, three).
///
/// # Errors
/// [`DesignError`] when a differential correction does not converge or K is singular.
pub fn removal_for_point(
    shooter: &Shooter<'_>,
    nominal: &Nominal,
    first: &TcmPartials,
    k0: &Matrix3<f64>,
    b: &Vector2<f64>,
    sc: &TcmScenario,
) -> Result<(Vector3<f64>, Vector3<f64>), DesignError> {
    let target = Vector3::new(b.x, b.y, nominal.target.z);
    let off = target - nominal.target;
    let guess = -velocity_correction(k0, &off, Targets::Two)
        .ok_or_else(|| DesignError::Numerical("K of the start state is singular".into()))?;
    let tol_b = sc.trajectory.tol_b_m;
    let tol_t = sc.trajectory.tol_t_s;
    let biased = shooter.correct(
        nominal.t0_tdb_s,
        &(nominal.x0 + extend_v(&guess)),
        nominal.t_eval_tdb_s,
        Targets::Two,
        tol_b,
        tol_t,
        |_| Ok(target),
    )?;
    let xb1 = shooter.propagate(nominal.t0_tdb_s, &biased.x0, first.epoch_tdb_s)?;
    let goal = nominal.target;
    let lin = velocity_correction(&first.k, &off, Targets::Two)
        .ok_or_else(|| DesignError::Numerical("K of TCM-1 is singular".into()))?;
    let r2 = shooter.correct(
        first.epoch_tdb_s,
        &(xb1 + extend_v(&lin)),
        nominal.t_eval_tdb_s,
        Targets::Two,
        tol_b,
        tol_t,
        |_| Ok(goal),
    )?;
    let dv2 = r2.dv_m_s + lin;
    let r3 = shooter.correct(
        first.epoch_tdb_s,
        &(xb1 + extend_v(&dv2)),
        nominal.t_eval_tdb_s,
        Targets::Three,
        tol_b,
        tol_t,
        |_| Ok(goal),
    )?;
    Ok((dv2, r3.dv_m_s + dv2))
}

/// FOM and implied σ_LTOF of the critical-plane injection model.
pub fn figure_of_merit(
    k1: &Matrix3<f64>,
    p_b: &Matrix2<f64>,
    noncritical_sigma_m_s: f64,
) -> Result<Fom, DesignError> {
    let (kp, n) = critical_plane(k1)
        .ok_or_else(|| DesignError::Numerical("B-plane rows of K1 are singular".into()))?;
    let p_v = kp * p_b * kp.transpose()
        + n * n.transpose() * (noncritical_sigma_m_s * noncritical_sigma_m_s);
    let kt = k1.row(2);
    let var_t = (kt * p_v * kt.transpose())[(0, 0)];
    Ok(Fom {
        p_b: *p_b,
        p_v,
        fom_m_s: p_v.trace().sqrt(),
        sigma_ltof_s: var_t.max(0.0).sqrt(),
    })
}

//! Linear covariance analysis of the TCM chain (20-tcm.md "Outputs": the cross-check of the
//! Monte Carlo delivery table), on the same matrices and the same guidance law as
//! [`crate::chain`].
//!
//! Mean μ and covariance P of δX (at t_eval) are propagated through the chain:
//! * injection: μ = δX_bias, P = Φ₁ (K⁺ P_B K⁺ᵀ + σ_nc² n̂n̂ᵀ) Φ₁ᵀ (or Φ(t_eval, t0) P0 Φᵀ for
//!   a user injection covariance); a retargeting at TCM-k adds its δX_ret to μ before TCM-k
//!   ([`crate::chain`]); the launch-vehicle depletion (non-Gaussian) is not in LinCov;
//! * TCM-k commands ΔV = f_k(ŷ), ŷ = M_k δX + n − the guidance law the Monte Carlo flies,
//!   [`Chain::command`]: the joint TCM-1/2(/3) plans, G_k(ŷ − o_k) otherwise, zero below the
//!   minimum burn. With ŷ ~ N(μ_y, C_yy), μ_y = M_k μ, C_yy = M_k P M_kᵀ + P_od, the moments
//!   E[f], Cov f, C_yf = E[(ŷ − μ_y) fᵀ] and the execution covariance E[C_Gates(f)] are taken
//!   by a product Gauss–Hermite rule in ŷ ([`marsnet_stats::cubature`], ŷ = μ_y + S z,
//!   S Sᵀ = C_yy). δX and ŷ jointly Gaussian gives C_xf = C_xy C_yy⁺ C_yf with C_xy = P M_kᵀ
//!   (the knowledge error is independent of δX); the executed ΔV is f + e, E[e | f] = 0, so
//!   μ⁺ = μ + Φ_k E[f],
//!   P⁺ = P + Φ_k C_xfᵀ + C_xf Φ_kᵀ + Φ_k (Cov f + E[C_Gates(f)]) Φ_kᵀ.
//!   For the linear law f = G(ŷ − o) this is exactly μ⁺ = A μ − Φ_k G o,
//!   P⁺ = A P Aᵀ + Φ_k G P_od Gᵀ Φ_kᵀ + Φ_k E[e eᵀ] Φ_kᵀ with A = I + Φ_k G M_k (the rule
//!   integrates the quadratic moments exactly). The Gates covariance depends on |ΔV| and its
//!   direction, so a single "spherical" execution error (the paper's covariance analysis) is
//!   not assumed.
//! * Delivery after TCM-k: M μ⁺, M P⁺ Mᵀ; σγ = √(g P⁺ gᵀ).
//!
//! *Mixture.* After TCM-1's plan δX is not Gaussian (the plan is nonlinear, and the Gates
//! covariance of the next burns depends on |ΔV|), so δX is carried as a Gaussian mixture. With
//! ŷ₁ = μ_y + S z at the nodes z_i (weights w_i) of a product Gauss–Hermite rule, δX₀ | ŷ₁ = y_i
//! is exactly N(μ + C_xy W z_i, P − (C_xy W)(C_xy W)ᵀ) (W = V Λ^-½, C_yy = V Λ Vᵀ), and after
//! the burn f₁(y_i) + e component i is N(μ + C_xy W z_i + Φ₁ f₁(y_i),
//! P − (C_xy W)(C_xy W)ᵀ + Φ₁ C_Gates(f₁(y_i)) Φ₁ᵀ) with weight w_i. Each component goes through
//! the later TCMs by the Gaussian update above; the rows are the mixture's moments
//! (μ = Σ wᵢμᵢ, P = Σ wᵢ(Pᵢ + μᵢμᵢᵀ) − μμᵀ). The TCM-1 row takes the same moments on a finer rule.
//! A linear TCM-1 keeps δX Gaussian: one component, exactly. The mixture is collapsed into one
//! Gaussian (its moments) before the second TCM after the last plan: from there on every law is
//! linear, carrying the mixture to TCM-6 instead moves the rows by < 0.1 %, and the single
//! Gaussian takes the 21-point rule that the Gates covariance of an approach burn needs (its
//! mean ΔV near zero, so the direction ẑ varies across the distribution: 5 points per component
//! were 2–4 % off in σ after TCM-4 with 2 km OD knowledge).
//!
//! *Minimum burn.* For the linear law with the threshold r, f = u (1 − 1{|u| < r}),
//! u = G(ŷ − o) ~ N(m_u, C_u = G C_yy Gᵀ): with the ball integrals a = E[u 1_B],
//! Q = E[u uᵀ 1_B] (a product rule over the ball |u| < r, Gauss–Legendre in radius and cos θ),
//! E[f] = m_u − a, E[f fᵀ] = C_u + m_u m_uᵀ − Q, C_uf = C_u − (Q − m_u aᵀ), and
//! C_yy⁻¹ C_yf = Gᵀ C_u⁻¹ C_uf; the execution covariance is E[C_Gates(u)] − E[C_Gates(u) 1_B].
//! A Gauss–Hermite rule alone resolves the threshold's step poorly. The two-target law (G of rank 2) and the plans take the general rule.
//!
//! Approximation (the only one against the sampled chain besides the rules' error): within a
//! component, a nonlinear law after TCM-1 (TCM-2 of the TCMs 1–3 plan, a skipped burn) leaves
//! it non-Gaussian, and the next TCM's moments are taken as if it were Gaussian with its
//! propagated mean and covariance. `crates/tcm/tests/tcm_lincov.rs` bounds the result against
//! the Monte Carlo.

use marsnet_stats::cubature::{gauss_hermite, unit_ball};
use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3, Vector6};
use rayon::prelude::*;

use crate::chain::{Chain, SampleError};

/// Gauss–Hermite points per axis of the rule in ŷ₁ for the moments after TCM-1 (31³ = 29 791
/// evaluations of the plan: its kinks need them — 15 points leave up to 10 % in σ there, 31 and 41
/// agree within 0.6 %).
pub const FIRST_ROW_POINTS: usize = 31;
/// Gauss–Hermite points per axis of the rule in ŷ₁ that splits δX into the mixture carried to
/// the later TCMs (15³ = 3375 components; their rows move by ≤ 2 % from 15 to 21 points).
pub const SPLIT_POINTS: usize = 15;
/// Gauss–Hermite points per axis of each component's rule at the later TCMs: the Gates
/// covariance over the linear law's ΔV.
pub const COMPONENT_POINTS: usize = 5;
/// Gauss–Hermite points per axis of the rule of a single Gaussian (a linear TCM-1, or after the
/// mixture is collapsed): 21³ = 9261 points.
pub const SINGLE_POINTS: usize = 21;
/// The same for a nonlinear law after TCM-1 (TCM-2 of the TCMs 1–3 plan), each point a
/// solve of the plan.
pub const COMPONENT_PLAN_POINTS: usize = 3;

/// LinCov result after one TCM.
#[derive(Debug, Clone, PartialEq)]
pub struct LinCovRow {
    /// Mean delivery δy (m, m, s).
    pub mean: Vector3<f64>,
    /// Delivery covariance (m², m², s²).
    pub cov: Matrix3<f64>,
    /// Mean entry flight-path angle deviation, rad.
    pub mean_fpa_rad: f64,
    /// σ of the entry flight-path angle, rad.
    pub sigma_fpa_rad: f64,
    /// Mean commanded ΔV, m/s.
    pub dv_mean: Vector3<f64>,
    /// Covariance of the commanded ΔV, (m/s)².
    pub dv_cov: Matrix3<f64>,
}

/// The moments of one TCM's commanded ΔV over ŷ ~ N(μ_y, C_yy) (module docs).
struct Moments {
    /// E[f].
    mean: Vector3<f64>,
    /// Cov f.
    cov: Matrix3<f64>,
    /// C_yy⁺ C_yf.
    gain: Matrix3<f64>,
    /// E[C_Gates(f)] over the executed burns.
    exec: Matrix3<f64>,
}

/// The points z and weights of the 3-D product of the n-point Gauss–Hermite rule (a over b
/// over c, the last axis fastest).
fn product_rule(n: usize) -> Vec<(Vector3<f64>, f64)> {
    let (nodes, weights) = gauss_hermite(n);
    let mut out = Vec::with_capacity(n.pow(3));
    for (a, wa) in nodes.iter().zip(&weights) {
        for (b, wb) in nodes.iter().zip(&weights) {
            for (c, wc) in nodes.iter().zip(&weights) {
                out.push((Vector3::new(*a, *b, *c), wa * wb * wc));
            }
        }
    }
    out
}

/// S (S Sᵀ = C) and W = V Λ^-½ on the positive eigenvalues (so C⁺ S = W), for symmetric
/// positive semi-definite C.
fn factors(c: &Matrix3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let e = c.symmetric_eigen();
    let floor = 1e-14 * e.eigenvalues.amax().max(f64::MIN_POSITIVE);
    let mut s = e.eigenvectors;
    let mut w = e.eigenvectors;
    for j in 0..3 {
        let l = e.eigenvalues[j];
        let (a, b) = if l > floor {
            (l.sqrt(), 1.0 / l.sqrt())
        } else {
            (0.0, 0.0)
        };
        for i in 0..3 {
            s[(i, j)] *= a;
            w[(i, j)] *= b;
        }
    }
    (s, w)
}

/// Radial, polar and azimuthal points of the rule over the minimum-burn ball.
const BALL_POINTS: (usize, usize, usize) = (4, 4, 8);

/// The moments of the linear law with the minimum burn, f = u (1 − 1{|u| < r}),
/// u = G(ŷ − o) ~ N(m_u, C_u) (module docs, *Minimum burn*); `None` when G or C_u is singular
/// (the two-target law), for the general rule.
fn linear_moments(
    chain: &Chain,
    g: &Matrix3<f64>,
    o: &Vector3<f64>,
    mu_y: &Vector3<f64>,
    c_yy: &Matrix3<f64>,
    rules: &Rules,
) -> Option<Moments> {
    // The algebra below needs G invertible (C_yf = G⁻¹ C_uf): the three-target laws.
    g.try_inverse()?;
    let m_u = g * (mu_y - o);
    let c_u = g * c_yy * g.transpose();
    let c_u = (c_u + c_u.transpose()) * 0.5;
    let chol = c_u.cholesky()?;
    let c_u_inv = chol.inverse();
    let det = chol.l().diagonal().product().powi(2);
    if !(det > 0.0 && det.is_finite()) {
        return None;
    }
    // Inside the ball: p = E[1_B], a = E[u 1_B], q = E[u uᵀ 1_B], c_in = E[C(u) 1_B].
    let r = chain.min_burn_m_s;
    let (mut a, mut q, mut c_in) = (Vector3::zeros(), Matrix3::zeros(), Matrix3::zeros());
    let lam_min = c_u.symmetric_eigenvalues().min().max(f64::MIN_POSITIVE);
    let far = (m_u.norm() - r) / lam_min.sqrt();
    if r > 0.0 && far < 12.0 {
        let norm = r.powi(3) / ((std::f64::consts::TAU).powf(1.5) * det.sqrt());
        for (p, w) in &rules.ball {
            let u = p * r;
            let d = u - m_u;
            let dens = w * norm * (-0.5 * (d.transpose() * c_u_inv * d)[(0, 0)]).exp();
            a += u * dens;
            q += u * u.transpose() * dens;
            c_in += chain.gates.covariance(&u) * dens;
        }
    }
    // Gates over all of N(m_u, C_u), then the ball's share removed.
    let (s, _) = factors(&c_u);
    let mut exec = Matrix3::zeros();
    for (z, wt) in &rules.linear {
        exec += chain.gates.covariance(&(m_u + s * z)) * *wt;
    }
    let mean = m_u - a;
    let second = c_u + m_u * m_u.transpose() - q;
    let c_uf = c_u - (q - m_u * a.transpose());
    // C_yy⁻¹ C_yf with C_yf = G⁻¹ C_uf and C_yy⁻¹ G⁻¹ = Gᵀ C_u⁻¹.
    Some(Moments {
        mean,
        cov: second - mean * mean.transpose(),
        gain: g.transpose() * c_u_inv * c_uf,
        exec: exec - c_in,
    })
}

fn moments(
    chain: &Chain,
    k: usize,
    mu_y: &Vector3<f64>,
    c_yy: &Matrix3<f64>,
    rule: &[(Vector3<f64>, f64)],
) -> Result<Moments, SampleError> {
    let (s, w) = factors(c_yy);
    let (mut ef, mut eff, mut ezf, mut exec) = (
        Vector3::zeros(),
        Matrix3::zeros(),
        Matrix3::zeros(),
        Matrix3::zeros(),
    );
    for &(z, wt) in rule {
        let f = chain.command(k, &(mu_y + s * z))?;
        ef += f * wt;
        eff += f * f.transpose() * wt;
        ezf += z * f.transpose() * wt;
        if f != Vector3::zeros() {
            exec += chain.gates.covariance(&f) * wt;
        }
    }
    Ok(Moments {
        mean: ef,
        cov: eff - ef * ef.transpose(),
        gain: w * ezf,
        exec,
    })
}

/// The rules of the component updates.
struct Rules {
    /// Gauss–Hermite (3-D product), for the Gates covariance of a linear law.
    linear: Vec<(Vector3<f64>, f64)>,
    /// Gauss–Hermite (3-D product), for a plan (nonlinear law).
    plan: Vec<(Vector3<f64>, f64)>,
    /// The unit ball, for the minimum burn.
    ball: Vec<(Vector3<f64>, f64)>,
}

/// One Gaussian of the mixture: weight, mean and covariance of δX.
#[derive(Debug, Clone)]
struct Component {
    weight: f64,
    mean: Vector6<f64>,
    cov: Matrix6<f64>,
}

/// Mixture moments of the commanded ΔV at one TCM: E[f] and E[f fᵀ].
#[derive(Default)]
struct DvMoments {
    mean: Vector3<f64>,
    second: Matrix3<f64>,
}

impl DvMoments {
    /// Cov f.
    fn cov(&self) -> Matrix3<f64> {
        self.second - self.mean * self.mean.transpose()
    }
}

/// The Gaussian update of one component through TCM `k` (module docs): its mean and
/// covariance after the TCM and the moments E[f], Cov f of the command.
fn update(
    chain: &Chain,
    k: usize,
    c: &mut Component,
    rules: &Rules,
) -> Result<Moments, SampleError> {
    let t = &chain.tcms[k];
    let m: Matrix3x6<f64> = t.m;
    let c_yy = m * c.cov * m.transpose() + t.od_cov;
    let (mu_y, c_yy) = (m * c.mean, (c_yy + c_yy.transpose()) * 0.5);
    let linear = chain
        .linear_law(k)
        .and_then(|(g, o)| linear_moments(chain, &g, &o, &mu_y, &c_yy, rules));
    let f = match linear {
        Some(f) => f,
        None => moments(chain, k, &mu_y, &c_yy, &rules.plan)?,
    };
    let cross = t.phi_v * (c.cov * m.transpose() * f.gain).transpose();
    c.mean += t.phi_v * f.mean;
    c.cov += cross + cross.transpose() + t.phi_v * (f.cov + f.exec) * t.phi_v.transpose();
    c.cov = (c.cov + c.cov.transpose()) * 0.5;
    Ok(f)
}

/// The components after TCM-1 (index 0): one per node y_i of the rule in ŷ₁, exactly
/// δX | ŷ₁ = y_i after the burn f₁(y_i) (module docs, *Mixture*).
fn split_at_first(
    chain: &Chain,
    mean: &Vector6<f64>,
    cov: &Matrix6<f64>,
    points: &[(Vector3<f64>, f64)],
) -> Result<(Vec<Component>, DvMoments), SampleError> {
    let t = &chain.tcms[0];
    let m: Matrix3x6<f64> = t.m;
    let c_yy = m * cov * m.transpose() + t.od_cov;
    let c_yy = (c_yy + c_yy.transpose()) * 0.5;
    let (s, w) = factors(&c_yy);
    // K = C_xy C_yy⁺ applied to y − μ_y = S z is C_xy W z; the conditional covariance is
    // P − C_xy C_yy⁺ C_yx = P − (C_xy W)(C_xy W)ᵀ.
    let gain = cov * m.transpose() * w;
    let conditional = cov - gain * gain.transpose();
    let mu_y = m * mean;
    let out: Vec<(Vector3<f64>, Component)> = points
        .par_iter()
        .map(|(z, weight)| {
            let f = chain.command(0, &(mu_y + s * z))?;
            let exec = if f == Vector3::zeros() {
                Matrix3::zeros()
            } else {
                chain.gates.covariance(&f)
            };
            let cov = conditional + t.phi_v * exec * t.phi_v.transpose();
            Ok((
                f,
                Component {
                    weight: *weight,
                    mean: mean + gain * z + t.phi_v * f,
                    cov: (cov + cov.transpose()) * 0.5,
                },
            ))
        })
        .collect::<Result<_, SampleError>>()?;
    let mut dv = DvMoments::default();
    for (f, c) in &out {
        dv.mean += f * c.weight;
        dv.second += f * f.transpose() * c.weight;
    }
    Ok((out.into_iter().map(|(_, c)| c).collect(), dv))
}

/// The mixture's mean and covariance.
fn mixture(parts: &[Component]) -> (Vector6<f64>, Matrix6<f64>) {
    let mut mean = Vector6::zeros();
    let mut second = Matrix6::zeros();
    for c in parts {
        mean += c.mean * c.weight;
        second += (c.cov + c.mean * c.mean.transpose()) * c.weight;
    }
    let cov = second - mean * mean.transpose();
    (mean, (cov + cov.transpose()) * 0.5)
}

/// The row of δX ~ (μ, P) after a TCM whose commanded ΔV has mean `dv_mean`, covariance
/// `dv_cov`.
fn row(
    chain: &Chain,
    mu: &Vector6<f64>,
    p: &Matrix6<f64>,
    dv_mean: Vector3<f64>,
    dv_cov: Matrix3<f64>,
) -> LinCovRow {
    LinCovRow {
        mean: chain.m * mu,
        cov: chain.m * p * chain.m.transpose(),
        mean_fpa_rad: (chain.g * mu)[(0, 0)],
        sigma_fpa_rad: (chain.g * p * chain.g.transpose())[(0, 0)].max(0.0).sqrt(),
        dv_mean,
        dv_cov,
    }
}

/// Run the covariance analysis.
///
/// # Errors
/// [`SampleError`] when the guidance law fails at a point of a rule (a joint optimization).
pub fn run(chain: &Chain) -> Result<Vec<LinCovRow>, SampleError> {
    let ball = {
        let (nr, nt, np) = BALL_POINTS;
        unit_ball(nr, nt, np)
    };
    let mixture_rules = Rules {
        linear: product_rule(COMPONENT_POINTS),
        plan: product_rule(COMPONENT_PLAN_POINTS),
        ball: ball.clone(),
    };
    let single = product_rule(SINGLE_POINTS);
    let single_rules = Rules {
        linear: single.clone(),
        plan: single,
        ball,
    };
    let mut mu: Vector6<f64> = chain.bias_dx;
    let p: Matrix6<f64> = chain.injection_covariance();
    let mut rows = Vec::with_capacity(chain.tcms.len());
    if let Some((0, dxr)) = &chain.retarget {
        mu += dxr;
    }
    let mut parts = if chain.linear_law(0).is_some() {
        let mut one = Component {
            weight: 1.0,
            mean: mu,
            cov: p,
        };
        let f = update(chain, 0, &mut one, &single_rules)?;
        rows.push(row(chain, &one.mean, &one.cov, f.mean, f.cov));
        vec![one]
    } else {
        let (fine, f1) = split_at_first(chain, &mu, &p, &product_rule(FIRST_ROW_POINTS))?;
        let (m1, p1) = mixture(&fine);
        drop(fine);
        rows.push(row(chain, &m1, &p1, f1.mean, f1.cov()));
        split_at_first(chain, &mu, &p, &product_rule(SPLIT_POINTS))?.0
    };
    let collapse_at = mixture_tcms(chain);
    for k in 1..chain.tcms.len() {
        if parts.len() > 1 && k >= collapse_at {
            let (mean, cov) = mixture(&parts);
            parts = vec![Component {
                weight: 1.0,
                mean,
                cov,
            }];
        }
        if let Some((kr, dxr)) = &chain.retarget
            && *kr == k
        {
            for c in &mut parts {
                c.mean += dxr;
            }
        }
        let rules = if parts.len() > 1 {
            &mixture_rules
        } else {
            &single_rules
        };
        let moments: Vec<Moments> = parts
            .par_iter_mut()
            .map(|c| update(chain, k, c, rules))
            .collect::<Result<_, _>>()?;
        let mut dv = DvMoments::default();
        for (c, f) in parts.iter().zip(&moments) {
            dv.mean += f.mean * c.weight;
            dv.second += (f.cov + f.mean * f.mean.transpose()) * c.weight;
        }
        let (mk, pk) = mixture(&parts);
        rows.push(row(chain, &mk, &pk, dv.mean, dv.cov()));
    }
    Ok(rows)
}

/// The TCM index before which the mixture is collapsed into one Gaussian: after the last
/// plan and the linear TCM that follows it (whose Gates covariance sees the plan's
/// heavy-tailed ΔV).
fn mixture_tcms(chain: &Chain) -> usize {
    let last_plan = (0..chain.tcms.len())
        .filter(|&k| chain.linear_law(k).is_none())
        .max()
        .unwrap_or(0);
    last_plan + 2
}

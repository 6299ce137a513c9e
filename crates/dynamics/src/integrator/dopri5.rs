//! The Dormand–Prince 5(4) stepper, its controller, dense output and event handling.

use nalgebra::SVector;

use super::OdeSystem;
use super::events::{Event, EventHit};
use super::tableau::*;

/// Integration tolerances and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per component (units of the state).
    pub atol: SVector<f64, N>,
    /// Largest step magnitude allowed, s.
    pub max_step: f64,
    /// First step magnitude; `None` picks it automatically (Hairer's starting-step algorithm).
    pub initial_step: Option<f64>,
    /// Accepted plus rejected steps before giving up.
    pub max_steps: usize,
    /// Time tolerance of event location, s.
    pub event_time_tol: f64,
}

impl<const N: usize> Options<N> {
    /// Tolerances with one absolute tolerance for every component; no step limit.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol: SVector::repeat(atol),
            max_step: f64::INFINITY,
            initial_step: None,
            max_steps: 1_000_000,
            event_time_tol: 1e-6,
        }
    }

    /// Replace the per-component absolute tolerances.
    pub fn with_atol(mut self, atol: SVector<f64, N>) -> Self {
        self.atol = atol;
        self
    }

    /// Limit the step magnitude, s.
    pub fn with_max_step(mut self, max_step: f64) -> Self {
        self.max_step = max_step;
        self
    }

    /// The first option outside its allowed range, with its value.
    fn validate<E: std::error::Error + 'static>(&self) -> Result<(), IntegrationError<E>> {
        let atol = self.atol.iter().copied().enumerate();
        let checks = [(OptionName::Rtol, self.rtol)]
            .into_iter()
            .chain(atol.map(|(component, v)| (OptionName::Atol { component }, v)))
            .chain([(OptionName::MaxStep, self.max_step)])
            .chain(self.initial_step.map(|h| (OptionName::InitialStep, h)))
            .chain([(OptionName::EventTimeTol, self.event_time_tol)]);
        for (option, value) in checks {
            if !option.allows(value) {
                return Err(IntegrationError::InvalidOption { option, value });
            }
        }
        Ok(())
    }
}

/// An integration option that has an allowed range ([`IntegrationError::InvalidOption`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OptionName {
    /// [`Options::rtol`].
    Rtol,
    /// One component of [`Options::atol`].
    Atol {
        /// Index of the state component.
        component: usize,
    },
    /// [`Options::max_step`].
    MaxStep,
    /// [`Options::initial_step`].
    InitialStep,
    /// [`Options::event_time_tol`].
    EventTimeTol,
}

impl OptionName {
    /// What the option must be, for messages.
    pub fn requirement(self) -> &'static str {
        match self {
            Self::MaxStep => "> 0",
            _ => "finite and > 0",
        }
    }

    /// Whether `value` is allowed (`max_step` may be infinite: no limit).
    fn allows(self, value: f64) -> bool {
        match self {
            Self::MaxStep => value > 0.0,
            _ => value.is_finite() && value > 0.0,
        }
    }
}

impl std::fmt::Display for OptionName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Rtol => f.write_str("rtol"),
            Self::Atol { component } => write!(f, "atol[{component}]"),
            Self::MaxStep => f.write_str("max_step"),
            Self::InitialStep => f.write_str("initial_step"),
            Self::EventTimeTol => f.write_str("event_time_tol"),
        }
    }
}

/// The continuous extension of one accepted step: y(t) for t between the step's end points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseSegment<const N: usize> {
    t0: f64,
    h: f64,
    /// End of validity: `t0 + h`, or the time of a terminal event inside the step.
    t1: f64,
    r: [SVector<f64, N>; 5],
    /// False when a terminal event cut the step (`t1` before the step's end).
    whole: bool,
}

impl<const N: usize> DenseSegment<N> {
    /// Time at the start of the step.
    pub fn t_start(&self) -> f64 {
        self.t0
    }

    /// Time at the end of the step.
    pub fn t_end(&self) -> f64 {
        self.t1
    }

    /// The state at the start of the step.
    pub fn y_start(&self) -> SVector<f64, N> {
        self.r[0]
    }

    /// The state at the end of the step.
    pub fn y_end(&self) -> SVector<f64, N> {
        self.eval(self.t1)
    }

    /// Whether the segment ends where its step ends (no terminal event cut it). Then the last
    /// right-hand-side evaluation before the observer saw the segment was at its end,
    /// (t_end, y_end): the FSAL stage of Dormand–Prince, which the next step starts from.
    pub fn is_whole(&self) -> bool {
        self.whole
    }

    /// Interpolated state at `t` (4th order; meant for t inside the step, extrapolates outside).
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        self.r[0] + (self.r[1] + (self.r[2] + (self.r[3] + self.r[4] * s1) * s) * s1) * s
    }
}

/// The end of an integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<const N: usize> {
    /// Final time: `t_end`, or the time of the terminal event.
    pub t: f64,
    /// State at `t`.
    pub y: SVector<f64, N>,
    /// Every event located, in the order of integration.
    pub events: Vec<EventHit<N>>,
    /// Index of the terminal event that stopped the integration, if any.
    pub terminated_by: Option<usize>,
    /// Accepted steps.
    pub steps_accepted: usize,
    /// Rejected steps.
    pub steps_rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Why an integration failed.
#[derive(Debug, thiserror::Error)]
pub enum IntegrationError<E: std::error::Error + 'static> {
    /// The model's right-hand side failed.
    #[error("equations of motion failed at t = {t} s")]
    Model {
        /// Time of the failing evaluation.
        t: f64,
        /// The model's error.
        #[source]
        source: E,
    },
    /// The step size fell below what floating point resolves at this time.
    #[error(
        "step size underflow at t = {t} s (h = {h:e} s); the solution may be singular or non-finite"
    )]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// Last step tried.
        h: f64,
    },
    /// Too many steps.
    #[error("more than {max_steps} steps before reaching the end (stopped at t = {t} s)")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// An option is outside its allowed range.
    #[error(
        "invalid integration input: {option} must be {} (got {value})",
        option.requirement()
    )]
    InvalidOption {
        /// Which option.
        option: OptionName,
        /// Its value.
        value: f64,
    },
    /// The start or end time is NaN or infinite.
    #[error(
        "invalid integration input: start and end times must be finite (t0 = {t0}, t_end = \
         {t_end})"
    )]
    NonFiniteTime {
        /// Start time, s.
        t0: f64,
        /// End time, s.
        t_end: f64,
    },
    /// A component of the initial state is NaN or infinite.
    #[error("invalid integration input: initial state is not finite: {state:?}")]
    NonFiniteState {
        /// The initial state.
        state: Vec<f64>,
    },
}

/// The RMS error norm of Hairer's `DOPRI5`.
#[inline]
fn error_norm<const N: usize>(
    err: &SVector<f64, N>,
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    opts: &Options<N>,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let sk = opts.atol[i] + opts.rtol * y0[i].abs().max(y1[i].abs());
        let q = err[i] / sk;
        sum += q * q;
    }
    (sum / N as f64).sqrt()
}

#[inline]
fn scaled_norm<const N: usize>(v: &SVector<f64, N>, y: &SVector<f64, N>, opts: &Options<N>) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let q = v[i] / (opts.atol[i] + opts.rtol * y[i].abs());
        sum += q * q;
    }
    (sum / N as f64).sqrt()
}

struct Counted<'s, S> {
    sys: &'s S,
    evaluations: usize,
}

impl<S> Counted<'_, S> {
    #[inline]
    fn f<const N: usize>(
        &mut self,
        t: f64,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, IntegrationError<S::Error>>
    where
        S: OdeSystem<N>,
    {
        self.evaluations += 1;
        self.sys
            .derivative(t, y)
            .map_err(|source| IntegrationError::Model { t, source })
    }
}

/// Locate a zero of `g` on a dense segment inside `[ta, tb]` (g(ta)·g(tb) ≤ 0) by the Illinois
/// method, to within `tol` in time.
fn locate<const N: usize>(
    seg: &DenseSegment<N>,
    g: &(dyn Fn(f64, &SVector<f64, N>) -> f64 + Sync),
    mut ta: f64,
    mut ga: f64,
    mut tb: f64,
    mut gb: f64,
    tol: f64,
) -> f64 {
    if gb == 0.0 {
        return tb;
    }
    let mut side = 0i8;
    for _ in 0..200 {
        if (tb - ta).abs() <= tol {
            break;
        }
        let mut tc = (ta * gb - tb * ga) / (gb - ga);
        if !tc.is_finite() || (tc - ta) * (tc - tb) > 0.0 {
            tc = 0.5 * (ta + tb);
        }
        let gc = g(tc, &seg.eval(tc));
        if gc == 0.0 {
            return tc;
        }
        if (gc > 0.0) == (gb > 0.0) {
            tb = tc;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            ta = tc;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    // Report the end of the final bracket that lies past the crossing, so that the reported
    // state is on the far side of the event surface (e.g. at or below the ground for impact).
    tb
}

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2; // smallest step ratio
const FAC_MAX: f64 = 10.0; // largest step ratio
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;

/// Integrate `sys` from `(t0, y0)` to `t_end` (forward or backward), locating `events` and
/// handing every accepted step's dense segment to `observer`.
pub fn integrate<S, const N: usize>(
    sys: &S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options<N>,
    events: &[Event<'_, N>],
    mut observer: impl FnMut(&DenseSegment<N>),
) -> Result<Solution<N>, IntegrationError<S::Error>>
where
    S: OdeSystem<N>,
{
    opts.validate()?;
    if !t0.is_finite() || !t_end.is_finite() {
        return Err(IntegrationError::NonFiniteTime { t0, t_end });
    }
    if y0.iter().any(|v| !v.is_finite()) {
        return Err(IntegrationError::NonFiniteState {
            state: y0.as_slice().to_vec(),
        });
    }
    let mut f = Counted {
        sys,
        evaluations: 0,
    };
    let mut sol = Solution {
        t: t0,
        y: y0,
        events: Vec::new(),
        terminated_by: None,
        steps_accepted: 0,
        steps_rejected: 0,
        evaluations: 0,
    };
    if t_end == t0 {
        return Ok(sol);
    }
    let dir = (t_end - t0).signum();
    let mut t = t0;
    let mut y = y0;
    let mut k1 = f.f(t, &y)?;
    let mut g_prev: Vec<f64> = events.iter().map(|e| (e.g)(t, &y)).collect();

    let mut h = match opts.initial_step {
        Some(h) => h.min(opts.max_step),
        None => initial_step(&mut f, t, &y, &k1, dir, opts)?,
    }
    .min((t_end - t0).abs());
    let mut err_old = 1e-4_f64;
    let mut last_rejected = false;
    let mut steps = 0usize;

    loop {
        let remaining = (t_end - t) * dir;
        // Rounding in t += h can leave a remainder of a few ulps: that is the end.
        let tiny = 1e-13 * t.abs().max(t_end.abs()).max(1.0);
        if remaining <= tiny {
            t = t_end;
            break;
        }
        // Take the last step whole rather than leave a sliver behind.
        let last = h >= remaining - tiny;
        if last {
            h = remaining;
        }
        if h < 1e-14 * t.abs().max(1.0) {
            return Err(IntegrationError::StepSizeUnderflow { t, h: h * dir });
        }
        steps += 1;
        if steps > opts.max_steps {
            return Err(IntegrationError::TooManySteps {
                t,
                max_steps: opts.max_steps,
            });
        }
        let hs = h * dir;
        let y2 = y + k1 * (hs * A21);
        let k2 = f.f(t + C2 * hs, &y2)?;
        let y3 = y + (k1 * A31 + k2 * A32) * hs;
        let k3 = f.f(t + C3 * hs, &y3)?;
        let y4 = y + (k1 * A41 + k2 * A42 + k3 * A43) * hs;
        let k4 = f.f(t + C4 * hs, &y4)?;
        let y5 = y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * hs;
        let k5 = f.f(t + C5 * hs, &y5)?;
        let y6 = y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * hs;
        let t_new = if last { t_end } else { t + hs };
        let k6 = f.f(t_new, &y6)?;
        let y_new = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * hs;
        let k7 = f.f(t_new, &y_new)?;
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * hs;
        let err = error_norm(&e, &y, &y_new, opts);

        if !err.is_finite() {
            // A non-finite trial state: shrink hard and retry.
            sol.steps_rejected += 1;
            last_rejected = true;
            h *= FAC_MIN;
            continue;
        }
        let fac11 = err.powf(EXPO1);
        if err <= 1.0 {
            sol.steps_accepted += 1;
            let ydiff = y_new - y;
            let bspl = k1 * hs - ydiff;
            let seg = DenseSegment {
                t0: t,
                h: t_new - t,
                t1: t_new,
                r: [
                    y,
                    ydiff,
                    bspl,
                    ydiff - k7 * hs - bspl,
                    (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * hs,
                ],
                whole: true,
            };
            // Events over this step.
            let mut stop: Option<(usize, f64)> = None;
            for (i, ev) in events.iter().enumerate() {
                let g1 = (ev.g)(t_new, &y_new);
                if ev.direction.matches(g_prev[i], g1) {
                    let te = locate(&seg, ev.g, t, g_prev[i], t_new, g1, opts.event_time_tol);
                    sol.events.push(EventHit {
                        index: i,
                        name: ev.name,
                        t: te,
                        y: seg.eval(te),
                    });
                    if ev.terminal && stop.is_none_or(|(_, ts)| (te - ts) * dir < 0.0) {
                        stop = Some((i, te));
                    }
                }
                g_prev[i] = g1;
            }
            if let Some((i, te)) = stop {
                // Drop hits that fall after the terminal one, keep order of integration.
                sol.events.retain(|hit| (hit.t - te) * dir <= 0.0);
                sol.events
                    .sort_by(|a, b| ((a.t - b.t) * dir).total_cmp(&0.0));
                let mut cut = seg;
                cut.t1 = te; // the observer sees the step only up to the event
                cut.whole = false;
                if te != t {
                    observer(&cut);
                }
                sol.t = te;
                sol.y = seg.eval(te);
                sol.terminated_by = Some(i);
                sol.evaluations = f.evaluations;
                return Ok(sol);
            }
            observer(&seg);
            t = t_new;
            y = y_new;
            k1 = k7;
            let mut fac = fac11 / err_old.powf(BETA);
            fac = (fac / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let mut h_new = h / fac;
            if last_rejected {
                h_new = h_new.min(h);
            }
            h = h_new.min(opts.max_step);
            err_old = err.max(1e-4);
            last_rejected = false;
        } else {
            sol.steps_rejected += 1;
            h /= (fac11 / SAFETY).min(1.0 / FAC_MIN);
            last_rejected = true;
        }
    }
    sol.t = t;
    sol.y = y;
    sol.evaluations = f.evaluations;
    Ok(sol)
}

/// Hairer's automatic choice of the first step (Solving ODEs I, §II.4).
fn initial_step<S, const N: usize>(
    f: &mut Counted<'_, S>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    dir: f64,
    opts: &Options<N>,
) -> Result<f64, IntegrationError<S::Error>>
where
    S: OdeSystem<N>,
{
    let d0 = scaled_norm(y0, y0, opts);
    let d1 = scaled_norm(f0, y0, opts);
    let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(opts.max_step);
    let y1 = y0 + f0 * (h0 * dir);
    let f1 = f.f(t0 + h0 * dir, &y1)?;
    let d2 = scaled_norm(&(f1 - f0), y0, opts) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(opts.max_step))
}

//! Integrator tests against analytic solutions.
#![allow(clippy::unwrap_used)]

use std::convert::Infallible;

use nalgebra::Vector2;

use super::*;

/// Harmonic oscillator y'' = −y: exact y = cos t, y' = −sin t.
struct Oscillator;

impl OdeSystem<2> for Oscillator {
    type Error = Infallible;
    fn derivative(&self, _t: f64, y: &Vector2<f64>) -> Result<Vector2<f64>, Self::Error> {
        Ok(Vector2::new(y[1], -y[0]))
    }
}

#[derive(Debug, thiserror::Error)]
#[error("model refuses t > {0}")]
struct Refuse(f64);

struct Failing;
impl OdeSystem<2> for Failing {
    type Error = Refuse;
    fn derivative(&self, t: f64, y: &Vector2<f64>) -> Result<Vector2<f64>, Refuse> {
        if t > 1.0 {
            Err(Refuse(1.0))
        } else {
            Ok(Vector2::new(y[1], -y[0]))
        }
    }
}

/// Integrates `sys` from `y(0) = (1, 0)` (the oscillator's `cos t`) to `t_end`.
fn from_cos<S: OdeSystem<2>>(
    sys: &S,
    t_end: f64,
    opts: &Options<2>,
    events: &[Event<'_, 2>],
    observer: impl FnMut(&DenseSegment<2>),
) -> Result<Solution<2>, IntegrationError<S::Error>> {
    integrate(
        sys,
        0.0,
        Vector2::new(1.0, 0.0),
        t_end,
        opts,
        events,
        observer,
    )
}

/// [`from_cos`] for the oscillator without events or observer.
fn cos_to(t_end: f64, opts: &Options<2>) -> Result<Solution<2>, IntegrationError<Infallible>> {
    from_cos(&Oscillator, t_end, opts, &[], |_| {})
}

#[test]
fn analytic_oscillator_forward_and_backward() {
    let opts = Options::new(1e-12, 1e-14);
    for t_end in [25.0, -25.0] {
        let sol = cos_to(t_end, &opts).unwrap();
        let exact = Vector2::new(t_end.cos(), -t_end.sin());
        let err = (sol.y - exact).norm();
        assert!(
            err < 1e-9,
            "t_end {t_end}: expected {exact:?} got {:?} (err {err})",
            sol.y
        );
        assert_eq!(sol.t, t_end);
    }
}

#[test]
fn analytic_oscillator_dense_output_between_steps() {
    let opts = Options::new(1e-10, 1e-12);
    let mut worst = 0.0_f64;
    from_cos(&Oscillator, 10.0, &opts, &[], |seg| {
        for k in 1..8 {
            let t = seg.t_start() + (seg.t_end() - seg.t_start()) * k as f64 / 8.0;
            worst = worst.max((seg.eval(t)[0] - t.cos()).abs());
        }
    })
    .unwrap();
    assert!(worst < 1e-8, "dense output error {worst}");
}

#[test]
fn analytic_oscillator_events_at_zeros_of_cos() {
    let opts = Options::new(1e-10, 1e-12);
    let g = |_t: f64, y: &Vector2<f64>| y[0];
    // The oscillator to t = 10 with one event on cos t = 0.
    let run = |name, direction, terminal| {
        let event = Event {
            name,
            g: &g,
            direction,
            terminal,
        };
        from_cos(&Oscillator, 10.0, &opts, &[event], |_| {}).unwrap()
    };
    let sol = run("zero", Direction::Any, false);
    // cos t = 0 at π/2 + kπ: 1.5708, 4.7124, 7.8540.
    assert_eq!(sol.events.len(), 3, "{:?}", sol.events);
    for (k, hit) in sol.events.iter().enumerate() {
        let exact = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::PI;
        assert!(
            (hit.t - exact).abs() < 1e-7,
            "event {k}: expected {exact} got {}",
            hit.t
        );
    }
    // Falling only: the first and third; a terminal event stops the run there.
    let sol = run("down", Direction::Falling, true);
    assert_eq!(sol.terminated_by, Some(0));
    assert!((sol.t - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
    assert!(sol.y[0].abs() < 1e-7);
}

#[test]
fn model_errors_are_reported_not_panicked() {
    let opts = Options::new(1e-10, 1e-12);
    let e = from_cos(&Failing, 5.0, &opts, &[], |_| {}).unwrap_err();
    assert!(matches!(e, IntegrationError::Model { .. }), "{e}");
    let mut few = Options::<2>::new(1e-12, 1e-14);
    few.max_steps = 3;
    let e = cos_to(100.0, &few).unwrap_err();
    assert!(matches!(e, IntegrationError::TooManySteps { .. }), "{e}");
}

#[test]
fn bad_input_names_what_is_invalid() {
    let ok = Options::<2>::new(1e-10, 1e-12);
    let with = |f: fn(&mut Options<2>)| {
        let mut o = ok;
        f(&mut o);
        o
    };
    let cases: [(Options<2>, f64, [f64; 2], &str); 8] = [
        (
            Options::new(-1.0, 1e-12),
            5.0,
            [1.0, 0.0],
            "rtol must be finite and > 0 (got -1)",
        ),
        (
            with(|o| o.atol[1] = 0.0),
            5.0,
            [1.0, 0.0],
            "atol[1] must be finite and > 0 (got 0)",
        ),
        (
            with(|o| o.max_step = f64::NAN),
            5.0,
            [1.0, 0.0],
            "max_step must be > 0 (got NaN)",
        ),
        (
            with(|o| o.initial_step = Some(f64::INFINITY)),
            5.0,
            [1.0, 0.0],
            "initial_step must be finite and > 0 (got inf)",
        ),
        (
            with(|o| o.event_time_tol = 0.0),
            5.0,
            [1.0, 0.0],
            "event_time_tol must be finite and > 0 (got 0)",
        ),
        (
            ok,
            f64::INFINITY,
            [1.0, 0.0],
            "start and end times must be finite (t0 = 0, t_end = inf)",
        ),
        (
            ok,
            5.0,
            [f64::NAN, 0.0],
            "initial state is not finite: [NaN, 0.0]",
        ),
        (
            ok.with_max_step(f64::INFINITY),
            f64::NAN,
            [1.0, 0.0],
            "start and end times must be finite (t0 = 0, t_end = NaN)",
        ),
    ];
    for (opts, t_end, y0, want) in cases {
        let got = integrate(&Oscillator, 0.0, y0.into(), t_end, &opts, &[], |_| {});
        match got {
            Ok(sol) => panic!("`{want}`: expected an error, got {sol:?}"),
            Err(e) => assert_eq!(e.to_string(), format!("invalid integration input: {want}")),
        }
    }
}

#[test]
fn max_step_is_respected_and_zero_length_is_identity() {
    let opts = Options::new(1e-6, 1e-8).with_max_step(0.1);
    let mut largest = 0.0_f64;
    from_cos(&Oscillator, 3.0, &opts, &[], |s| {
        largest = largest.max(s.t_end() - s.t_start());
    })
    .unwrap();
    assert!(largest <= 0.1 + 1e-15, "largest step {largest}");
    let sol = integrate(
        &Oscillator,
        2.0,
        Vector2::new(1.0, 0.5),
        2.0,
        &opts,
        &[],
        |_| {},
    )
    .unwrap();
    assert_eq!(sol.y, Vector2::new(1.0, 0.5));
}

#[test]
fn order_of_convergence_is_five() {
    // Fixed steps via a huge tolerance and max_step: error ratio for h and h/2 ≈ 2^5 = 32.
    let run = |h: f64| {
        let mut o = Options::new(1.0, 1.0).with_max_step(h);
        o.initial_step = Some(h);
        let sol = cos_to(2.0, &o).unwrap();
        (sol.y[0] - 2f64.cos()).abs()
    };
    // Errors for h = 0.2, 0.1, 0.05, 0.025, 0.0125 fall by 11, 24, 29, 33: the asymptotic
    // ratio 2^5 is approached from below; compare in the asymptotic range.
    let ratio = run(0.05) / run(0.025);
    assert!(
        (ratio - 32.0).abs() < 6.0,
        "expected ≈32 (5th order), got {ratio}"
    );
}

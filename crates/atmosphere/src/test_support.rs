//! Helpers shared by the unit tests of this crate.

/// Assert that an error message mentions every one of `parts`.
pub(crate) fn assert_contains(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(
            msg.contains(p),
            "expected message to contain `{p}`, got: {msg}"
        );
    }
}

/// Five log-ratio profiles on four altitudes (the fixture of the Karhunen–Loève tests).
pub(crate) fn five_profiles() -> Vec<Vec<f64>> {
    vec![
        vec![0.1, 0.2, -0.1, 0.5],
        vec![-0.2, 0.0, 0.3, -0.4],
        vec![0.05, -0.3, 0.1, 0.2],
        vec![0.0, 0.1, -0.2, -0.1],
        vec![0.3, 0.25, 0.0, 0.6],
    ]
}

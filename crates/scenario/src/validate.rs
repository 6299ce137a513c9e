//! Semantic validation of a deserialised scenario: [`Validate`] and its [`Invalid`] problems.

/// A value-range problem found after deserialisation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    /// Dotted key path, e.g. `probe.beta_kg_m2`.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Invalid {
    /// A problem at `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Semantic validation of a deserialised scenario.
pub trait Validate {
    /// Every problem found (empty when valid).
    fn validate(&self) -> Vec<Invalid>;

    /// Make relative file paths in the scenario absolute against `base` (the scenario file's
    /// directory), so the resolved `config.toml` works from anywhere. Default: no paths.
    fn resolve_paths(&mut self, base: &std::path::Path) {
        let _ = base;
    }
}

/// Push a problem unless `value` is finite and satisfies `ok`.
pub fn check(out: &mut Vec<Invalid>, key: &str, value: f64, ok: bool, allowed: &str) {
    if !value.is_finite() || !ok {
        out.push(Invalid::new(
            key,
            format!("must be {allowed} (got {value})"),
        ));
    }
}

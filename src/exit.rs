//! Exit codes (00-product.md): 0 success, 1 analysis failure, 2 usage or input error.

/// A failed command, classified for its exit code.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: scenario file, override, output directory (exit 2).
    Input(anyhow::Error),
    /// The analysis could not complete (exit 1).
    Analysis(anyhow::Error),
}

impl Failure {
    /// The process exit code.
    pub fn code(&self) -> i32 {
        match self {
            Failure::Input(_) => 2,
            Failure::Analysis(_) => 1,
        }
    }

    /// The error with its cause chain, one readable message.
    pub fn message(&self) -> String {
        let e = match self {
            Failure::Input(e) | Failure::Analysis(e) => e,
        };
        format!("error: {}", marsnet_engine::error_chain(e.as_ref()))
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Analysis(e)
    }
}

//! [`Outputs`]: the sink a study writes its files into (the staged output folder and the open
//! run.mcap, whose header, metadata and config attachment the engine has written).

use std::path::PathBuf;

use marsnet_output::{CsvTable, McapLog, OutputDir, OutputError};
use serde::Serialize;

/// The staged output folder of a run and its open run.mcap.
#[derive(Debug)]
pub struct Outputs<'a> {
    dir: &'a OutputDir,
    mcap: &'a mut McapLog,
}

impl<'a> Outputs<'a> {
    pub(crate) fn new(dir: &'a OutputDir, mcap: &'a mut McapLog) -> Self {
        Self { dir, mcap }
    }

    /// Write a CSV table `name` (e.g. `table1.csv`).
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn csv(&self, name: &str, table: &CsvTable) -> Result<(), OutputError> {
        self.dir.write_csv(name, table)
    }

    /// Write raw bytes to `name`.
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn bytes(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        self.dir.write_bytes(name, bytes)
    }

    /// Write `value` as JSON to `name`.
    ///
    /// # Errors
    /// The value cannot be serialised or the file written.
    pub fn json(&self, name: &str, value: &impl Serialize) -> Result<(), OutputError> {
        self.dir.write_json(name, value)
    }

    /// The run's MCAP log (messages in non-decreasing log time).
    pub fn mcap(&mut self) -> &mut McapLog {
        self.mcap
    }

    /// The folder for figures (`plots/`, created by the plot writers).
    pub fn plots_dir(&self) -> PathBuf {
        self.dir.path().join("plots")
    }
}

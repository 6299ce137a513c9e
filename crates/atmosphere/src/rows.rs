//! Naming the rows of a table or profile grid in error messages: the file's 1-based line when
//! the data came from text, else the 0-based row index; and the row checks shared by the
//! density table and the perturbation ensemble (finite values, increasing altitudes).

use crate::error::AtmosphereError;

/// Where a table's rows came from, for error locations.
pub(crate) struct Rows<'a> {
    /// Where the data came from (file path, `embedded:<name>`, `in-memory table`).
    pub(crate) origin: &'a str,
    /// 1-based line number of each row, if the data came from text.
    pub(crate) lines: Option<&'a [usize]>,
}

impl<'a> Rows<'a> {
    /// Rows built in memory: located by index.
    pub(crate) fn in_memory(origin: &'a str) -> Self {
        Self {
            origin,
            lines: None,
        }
    }

    /// Rows read from text: located by line.
    pub(crate) fn text(origin: &'a str, lines: &'a [usize]) -> Self {
        Self {
            origin,
            lines: Some(lines),
        }
    }

    /// `line N` (from text) or `row index N` (in memory).
    pub(crate) fn location(&self, row: usize) -> String {
        match self.lines.and_then(|l| l.get(row)) {
            Some(line) => format!("line {line}"),
            None => format!("row index {row}"),
        }
    }

    /// [`AtmosphereError::NonFinite`] for `column` at `row`.
    pub(crate) fn non_finite(
        &self,
        row: usize,
        column: &'static str,
        value: f64,
    ) -> AtmosphereError {
        AtmosphereError::NonFinite {
            origin: self.origin.to_owned(),
            location: self.location(row),
            column,
            value,
        }
    }

    /// [`AtmosphereError::NotIncreasing`] unless `altitudes_m[row]` is greater than the
    /// previous row's (row 0 always passes).
    pub(crate) fn check_increasing(
        &self,
        altitudes_m: &[f64],
        row: usize,
    ) -> Result<(), AtmosphereError> {
        match row
            .checked_sub(1)
            .map(|p| (altitudes_m[p], altitudes_m[row]))
        {
            Some((previous_m, altitude_m)) if altitude_m <= previous_m => {
                Err(AtmosphereError::NotIncreasing {
                    origin: self.origin.to_owned(),
                    location: self.location(row),
                    previous_m,
                    altitude_m,
                })
            }
            _ => Ok(()),
        }
    }
}

//! CSV tables: one header row (units in the column names), then rows. Numbers are written in
//! Rust's shortest round-trip form, so a reader recovers the exact f64; text cells that contain
//! a comma, quote or newline are quoted (RFC 4180).

/// A CSV table under construction.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CsvTable {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

/// A cell value.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number (NaN is written as an empty cell).
    Num(f64),
    /// An integer.
    Int(i64),
    /// Text.
    Text(String),
}

impl From<f64> for Cell {
    fn from(v: f64) -> Self {
        Cell::Num(v)
    }
}
impl From<usize> for Cell {
    fn from(v: usize) -> Self {
        Cell::Int(v as i64)
    }
}
impl From<i64> for Cell {
    fn from(v: i64) -> Self {
        Cell::Int(v)
    }
}
impl From<&str> for Cell {
    fn from(v: &str) -> Self {
        Cell::Text(v.to_string())
    }
}
impl From<String> for Cell {
    fn from(v: String) -> Self {
        Cell::Text(v)
    }
}
impl From<bool> for Cell {
    fn from(v: bool) -> Self {
        Cell::Text(v.to_string())
    }
}

/// The cell text of a number: Rust's shortest round-trip form, NaN as an empty cell (e.g.
/// "no line of sight", "not reached").
pub fn number_cell(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

fn escape(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl CsvTable {
    /// A table with these column names.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Append a row (must have as many cells as the header; checked in debug builds).
    pub fn push(&mut self, cells: Vec<Cell>) {
        debug_assert_eq!(cells.len(), self.header.len(), "row width");
        self.rows.push(
            cells
                .into_iter()
                .map(|c| match c {
                    Cell::Num(v) => number_cell(v),
                    Cell::Int(v) => v.to_string(),
                    Cell::Text(s) => escape(&s),
                })
                .collect(),
        );
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no data rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The CSV text.
    pub fn to_csv_string(&self) -> String {
        let mut s = self
            .header
            .iter()
            .map(|h| escape(h))
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.join(","));
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_text_is_quoted() {
        let mut t = CsvTable::new(["x_km", "name"]);
        t.push(vec![0.1f64.into(), "a,b".into()]);
        t.push(vec![f64::NAN.into(), "q\"".into()]);
        let s = t.to_csv_string();
        assert_eq!(s, "x_km,name\n0.1,\"a,b\"\n,\"q\"\"\"\n");
        let back: f64 = s
            .lines()
            .nth(1)
            .and_then(|l| l.split(',').next())
            .and_then(|v| v.parse().ok())
            .expect("number");
        assert_eq!(back, 0.1);
    }

    #[test]
    fn number_cells_are_shortest_round_trip_and_nan_is_empty() {
        assert_eq!(number_cell(0.1), "0.1");
        assert_eq!(number_cell(-2.0), "-2");
        assert_eq!(number_cell(f64::INFINITY), "inf");
        assert_eq!(number_cell(f64::NAN), "");
    }
}

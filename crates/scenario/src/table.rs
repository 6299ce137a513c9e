//! Numeric text tables with located errors: the one reader behind marsnet's table files
//! (atmosphere density tables, Mars-GRAM outputs, dispersion ensembles, Karhunen–Loève models,
//! antenna patterns).
//!
//! # Text
//!
//! * A leading UTF-8 byte-order mark is skipped; lines end in LF or CRLF; every line is trimmed
//!   of surrounding white space; blank lines are ignored everywhere.
//! * A **comment** is a line whose first non-blank character is `#`. Comments are not data;
//!   their text (after the `#`, trimmed) is available from [`TextTable::comments`] for formats
//!   that keep metadata there.
//! * The **header** is, by [`HeaderLine`], the first line that is neither blank nor a comment
//!   ([`HeaderLine::FirstContent`], the usual case) or the first non-blank line with a leading
//!   `#` removed ([`HeaderLine::FirstNonBlank`], as Mars-GRAM writes `# Var_X …`). It holds the
//!   column names.
//! * Every later non-blank, non-comment line is a **data row** and must have exactly as many
//!   fields as the header.
//! * Fields are separated by [`Separator::Comma`] (each field trimmed; `1,,2` has an empty
//!   middle field) or [`Separator::Whitespace`] (runs of blanks).
//! * Numbers are read with Rust's `f64` parser (`12`, `-3.5`, `1.5e-3`, `1E+2`; also `inf` and
//!   `NaN`, which callers reject where values must be finite). Only the columns asked for are
//!   parsed, so other columns may hold anything (Mars-GRAM writes `******` for overflows).
//! * Files are read by [`read_text`], at most [`MAX_TABLE_FILE_BYTES`] (64 MiB) of UTF-8, so a
//!   device such as `/dev/zero` is refused instead of read for ever.
//!
//! # Errors
//!
//! Every failure is a [`TableError`] naming the origin (file path, `embedded:<name>`, …), the
//! 1-based line, the column where there is one, and what is allowed (the expected header, the
//! field count). Readers of a particular format wrap it in their own error kind as its
//! [`source`](std::error::Error::source), so an atmosphere table failure says "atmosphere" and
//! an antenna pattern failure says "antenna pattern".
//!
//! # Use
//!
//! ```
//! use marsnet_scenario::table::{Columns, TableLayout, TextTable};
//!
//! const LAYOUT: TableLayout = TableLayout::csv("CSV", "`x_m,y_m` or `x_m,y_m,z_m`");
//! let text = "# a comment\nx_m, y_m\n0,1\n\n1,2.5\n";
//! let table = TextTable::parse(text, "demo.csv", LAYOUT)?;
//! let which = table.expect_one_of(&[&["x_m", "y_m"], &["x_m", "y_m", "z_m"]])?;
//! assert_eq!(which, 0);
//! let Columns { lines, values } = table.numbers(&["x_m", "y_m"])?;
//! assert_eq!(lines, [3, 5]);
//! assert_eq!(values, [vec![0.0, 1.0], vec![1.0, 2.5]]);
//! assert_eq!(table.comments().collect::<Vec<_>>(), [(1, "a comment")]);
//!
//! let bad = TextTable::parse("x_m,y_m\n0,oops\n", "bad.csv", LAYOUT)?
//!     .numbers(&["x_m", "y_m"])
//!     .unwrap_err();
//! assert_eq!(
//!     bad.to_string(),
//!     "bad.csv, line 2, column `y_m`: cannot parse `oops` as a number"
//! );
//! # Ok::<(), marsnet_scenario::table::TableError>(())
//! ```

use crate::read::{ReadError, read_text_capped};
use std::path::{Path, PathBuf};

/// The largest file [`read_text`] reads, bytes (64 MiB; the largest shipped table is < 1 MiB).
pub const MAX_TABLE_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// How the fields of a line are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Separator {
    /// Commas; each field is trimmed of surrounding white space.
    Comma,
    /// Runs of white space.
    Whitespace,
}

impl Separator {
    /// Appends the fields of `line` to `out`.
    fn split_into<'t>(self, line: &'t str, out: &mut Vec<&'t str>) {
        match self {
            Self::Comma => out.extend(line.split(',').map(str::trim)),
            Self::Whitespace => out.extend(line.split_whitespace()),
        }
    }

    /// The separator used to list column names in messages.
    fn joiner(self) -> &'static str {
        match self {
            Self::Comma => ",",
            Self::Whitespace => " ",
        }
    }
}

/// Which line is the header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeaderLine {
    /// The first line that is neither blank nor a `#` comment.
    FirstContent,
    /// The first non-blank line, a leading `#` removed (Mars-GRAM `Density.txt`).
    FirstNonBlank,
}

/// The layout of one table format and how messages describe it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TableLayout {
    /// Name of the format in messages, e.g. `CSV` or `Mars-GRAM OUTPUT`.
    pub format: &'static str,
    /// Description of the accepted header(s), e.g. "`altitude_m,density_kg_m3`".
    pub expected_header: &'static str,
    /// Field separator.
    pub separator: Separator,
    /// Which line is the header.
    pub header: HeaderLine,
}

impl TableLayout {
    /// Comma-separated, header on the first content line.
    pub const fn csv(format: &'static str, expected_header: &'static str) -> Self {
        Self {
            format,
            expected_header,
            separator: Separator::Comma,
            header: HeaderLine::FirstContent,
        }
    }

    /// White-space-separated, header on the first content line.
    pub const fn whitespace(format: &'static str, expected_header: &'static str) -> Self {
        Self {
            format,
            expected_header,
            separator: Separator::Whitespace,
            header: HeaderLine::FirstContent,
        }
    }

    /// The same layout with another header rule.
    pub const fn with_header(self, header: HeaderLine) -> Self {
        Self { header, ..self }
    }
}

/// Why a table could not be read. Every variant names the origin; those about the text name
/// the 1-based line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// The file could not be read (missing, unreadable, not UTF-8, too large).
    #[error("cannot read `{}`", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: ReadError,
    },

    /// There is no header line (the text is empty, blank or only comments).
    #[error("{origin}: no header line found; expected {expected}")]
    MissingHeader {
        /// Where the text came from.
        origin: String,
        /// Description of the accepted header(s).
        expected: &'static str,
    },

    /// The header is not one the format accepts.
    #[error("{origin}, line {line}: {format} header must be {expected}, found `{found}`")]
    Header {
        /// Where the text came from.
        origin: String,
        /// 1-based line of the header.
        line: usize,
        /// Name of the format.
        format: &'static str,
        /// The header line as found (trimmed).
        found: String,
        /// Description of the accepted header(s).
        expected: &'static str,
    },

    /// The header lacks a column the format needs.
    #[error(
        "{origin}, line {line}: {format} header has no `{column}` column; the header has: \
         {header}"
    )]
    MissingColumn {
        /// Where the text came from.
        origin: String,
        /// 1-based line of the header.
        line: usize,
        /// Name of the format.
        format: &'static str,
        /// The missing column.
        column: String,
        /// The header's column names.
        header: String,
    },

    /// A data row has another number of fields than the header.
    #[error("{origin}, line {line}: expected {expected} fields (as in the header), found {found}")]
    FieldCount {
        /// Where the text came from.
        origin: String,
        /// 1-based line.
        line: usize,
        /// Number of header fields.
        expected: usize,
        /// Number of fields on this line.
        found: usize,
    },

    /// A field is not a number.
    #[error("{origin}, line {line}, column `{column}`: cannot parse `{token}` as a number")]
    Parse {
        /// Where the text came from.
        origin: String,
        /// 1-based line.
        line: usize,
        /// Column name from the header.
        column: String,
        /// The offending field.
        token: String,
    },
}

impl TableError {
    /// Where the table came from: the file path or the origin given to [`TextTable::parse`].
    pub fn origin(&self) -> String {
        match self {
            Self::Io { path, .. } => path.display().to_string(),
            Self::MissingHeader { origin, .. }
            | Self::Header { origin, .. }
            | Self::MissingColumn { origin, .. }
            | Self::FieldCount { origin, .. }
            | Self::Parse { origin, .. } => origin.clone(),
        }
    }
}

/// The text of a table file, at most [`MAX_TABLE_FILE_BYTES`]; errors name the path.
pub fn read_text(path: &Path) -> Result<String, TableError> {
    read_text_capped(path, MAX_TABLE_FILE_BYTES).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Numbers read from some columns of a table, column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// 1-based line of each data row, in file order.
    pub lines: Vec<usize>,
    /// `values[k][i]`: the `k`-th requested column at row `i`.
    pub values: Vec<Vec<f64>>,
}

/// A table's header, data rows and comments, split into lines (borrowing the text).
#[derive(Debug, Clone)]
pub struct TextTable<'t> {
    origin: String,
    layout: TableLayout,
    header_line: usize,
    header: &'t str,
    names: Vec<&'t str>,
    /// `(line, trimmed text)` of every data row.
    rows: Vec<(usize, &'t str)>,
    /// `(line, text after '#', trimmed)` of every comment.
    comments: Vec<(usize, &'t str)>,
}

impl<'t> TextTable<'t> {
    /// Splits `text` by `layout` (see the [module docs](self)); `origin` names it in errors.
    /// Fails only when there is no header line.
    pub fn parse(text: &'t str, origin: &str, layout: TableLayout) -> Result<Self, TableError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut header: Option<(usize, &str)> = None;
        let (mut rows, mut comments) = (Vec::new(), Vec::new());
        for (i, raw) in text.lines().enumerate() {
            let (line, content) = (i + 1, raw.trim());
            if content.is_empty() {
                continue;
            }
            let comment = content.strip_prefix('#');
            match (header, comment) {
                (None, Some(rest)) if layout.header == HeaderLine::FirstNonBlank => {
                    header = Some((line, rest.trim()));
                }
                (None, None) => header = Some((line, content)),
                (_, Some(rest)) => comments.push((line, rest.trim())),
                (Some(_), None) => rows.push((line, content)),
            }
        }
        let Some((header_line, header)) = header else {
            return Err(TableError::MissingHeader {
                origin: origin.to_owned(),
                expected: layout.expected_header,
            });
        };
        let mut names = Vec::new();
        layout.separator.split_into(header, &mut names);
        Ok(Self {
            origin: origin.to_owned(),
            layout,
            header_line,
            header,
            names,
            rows,
            comments,
        })
    }

    /// Where the text came from.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// 1-based line of the header.
    pub fn header_line(&self) -> usize {
        self.header_line
    }

    /// The column names, in header order.
    pub fn columns(&self) -> &[&'t str] {
        &self.names
    }

    /// Index of the first column called `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|&n| n == name)
    }

    /// Number of data rows.
    pub fn row_count(&self) -> usize {
        self.rows.len()
    }

    /// `(line, text)` of every comment line, the text after the `#` and trimmed.
    pub fn comments(&self) -> impl Iterator<Item = (usize, &'t str)> + '_ {
        self.comments.iter().copied()
    }

    /// The header, if `valid(columns)`; else [`TableError::Header`].
    pub fn expect_header(&self, valid: impl FnOnce(&[&str]) -> bool) -> Result<(), TableError> {
        if valid(&self.names) {
            Ok(())
        } else {
            Err(TableError::Header {
                origin: self.origin.clone(),
                line: self.header_line,
                format: self.layout.format,
                found: self.header.to_owned(),
                expected: self.layout.expected_header,
            })
        }
    }

    /// Index in `headers` of the one the header equals exactly; else [`TableError::Header`].
    pub fn expect_one_of(&self, headers: &[&[&str]]) -> Result<usize, TableError> {
        let found = headers.iter().position(|h| *h == self.names.as_slice());
        self.expect_header(|_| found.is_some())?;
        Ok(found.unwrap_or_default())
    }

    /// The numbers of the columns called `names`, in that order (a missing one is
    /// [`TableError::MissingColumn`], the first missing in `names` order). Every data row must
    /// have the header's field count; only the named columns are parsed.
    pub fn numbers(&self, names: &[&str]) -> Result<Columns, TableError> {
        let index = names
            .iter()
            .map(|&name| {
                self.column(name).ok_or_else(|| TableError::MissingColumn {
                    origin: self.origin.clone(),
                    line: self.header_line,
                    format: self.layout.format,
                    column: name.to_owned(),
                    header: self.names.join(self.layout.separator.joiner()),
                })
            })
            .collect::<Result<Vec<usize>, _>>()?;
        self.numbers_at(&index)
    }

    /// The numbers of every column, in header order.
    pub fn all_numbers(&self) -> Result<Columns, TableError> {
        self.numbers_at(&(0..self.names.len()).collect::<Vec<_>>())
    }

    /// The numbers of the columns at `index` (each `< columns().len()`).
    fn numbers_at(&self, index: &[usize]) -> Result<Columns, TableError> {
        let mut values = vec![Vec::with_capacity(self.rows.len()); index.len()];
        let mut lines = Vec::with_capacity(self.rows.len());
        let mut fields = Vec::with_capacity(self.names.len());
        for &(line, content) in &self.rows {
            fields.clear();
            self.layout.separator.split_into(content, &mut fields);
            if fields.len() != self.names.len() {
                return Err(TableError::FieldCount {
                    origin: self.origin.clone(),
                    line,
                    expected: self.names.len(),
                    found: fields.len(),
                });
            }
            for (column, &i) in values.iter_mut().zip(index) {
                let token = fields[i];
                column.push(token.parse::<f64>().map_err(|_| TableError::Parse {
                    origin: self.origin.clone(),
                    line,
                    column: self.names[i].to_owned(),
                    token: token.to_owned(),
                })?);
            }
            lines.push(line);
        }
        Ok(Columns { lines, values })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: TableLayout = TableLayout::csv("CSV", "`a,b`");
    const WS: TableLayout = TableLayout::whitespace("Mars-GRAM OUTPUT", "a header with `a`");

    fn parse(text: &str, layout: TableLayout) -> TextTable<'_> {
        TextTable::parse(text, "t.txt", layout).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn splits_header_rows_and_comments() {
        let text = "\u{feff}# one\n\n a , b \r\n1,2\n  # two  \n3 ,4e-1\n";
        let t = parse(text, CSV);
        assert_eq!(t.header_line(), 3, "header line");
        assert_eq!(t.columns(), ["a", "b"], "columns");
        assert_eq!(t.row_count(), 2, "rows");
        assert_eq!(
            t.comments().collect::<Vec<_>>(),
            [(1, "one"), (5, "two")],
            "comments"
        );
        let read = t.all_numbers().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.lines, [4, 6], "lines");
        assert_eq!(read.values, [vec![1.0, 3.0], vec![2.0, 0.4]], "values");
        let t = parse(
            "#  a  b\n# c\n1 2\n",
            WS.with_header(HeaderLine::FirstNonBlank),
        );
        assert_eq!((t.header_line(), t.columns()), (1, &["a", "b"][..]));
        assert_eq!(t.comments().collect::<Vec<_>>(), [(2, "c")], "comments");
    }

    #[test]
    fn parses_only_the_named_columns() {
        let t = parse("x  a  y\n1 ****** 2\n3 4 5\n", WS);
        let read = t.numbers(&["y", "x"]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.values, [vec![2.0, 5.0], vec![1.0, 3.0]], "values");
        assert!(t.all_numbers().is_err(), "`******` is not a number");
    }

    #[test]
    fn errors_name_origin_line_column_and_what_is_allowed() {
        let cases: [(&str, TableLayout, &[&str], &str); 7] = [
            (
                "# only\n\n",
                CSV,
                &["a", "b"],
                "t.txt: no header line found; expected `a,b`",
            ),
            (
                "\n a,c\n1,2\n",
                CSV,
                &["a", "b"],
                "t.txt, line 2: CSV header must be `a,b`, found `a,c`",
            ),
            (
                "x y\n1 2\n",
                WS,
                &["a"],
                "t.txt, line 1: Mars-GRAM OUTPUT header has no `a` column; the header has: x y",
            ),
            (
                "a,b\n1,2\n1,2,3\n",
                CSV,
                &["a", "b"],
                "t.txt, line 3: expected 2 fields (as in the header), found 3",
            ),
            (
                "a,b\n1,\n",
                CSV,
                &["a", "b"],
                "t.txt, line 2, column `b`: cannot parse `` as a number",
            ),
            (
                "a b\n1 x\n",
                WS,
                &["b"],
                "t.txt, line 2, column `b`: cannot parse `x` as a number",
            ),
            (
                "a b\n1 2\n\n3\n",
                WS,
                &["a"],
                "t.txt, line 4: expected 2 fields (as in the header), found 1",
            ),
        ];
        for (text, layout, names, want) in cases {
            let got = TextTable::parse(text, "t.txt", layout).and_then(|t| {
                t.expect_header(|n| layout.separator == Separator::Whitespace || n == names)?;
                t.numbers(names)
            });
            match got {
                Ok(c) => panic!("{text:?}: expected `{want}`, got {c:?}"),
                Err(e) => {
                    assert_eq!(e.to_string(), want, "{text:?}");
                    assert_eq!(e.origin(), "t.txt", "{text:?}: origin");
                }
            }
        }
    }

    #[test]
    fn files_are_read_up_to_the_cap() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let path = dir.path().join("t.csv");
        std::fs::write(&path, "a,b\n1,2\n").unwrap_or_else(|e| panic!("{e}"));
        let small = read_text_capped(&path, 8);
        let large = read_text_capped(&path, 7);
        std::fs::write(&path, b"a,b\n\xff,2\n").unwrap_or_else(|e| panic!("{e}"));
        let binary = read_text(&path);
        assert!(
            matches!(small, Ok(t) if t == "a,b\n1,2\n"),
            "8 bytes fit a cap of 8"
        );
        assert!(
            matches!(large, Err(ReadError::TooLarge { limit_bytes: 7 })),
            "8 bytes exceed a cap of 7"
        );
        match binary {
            Err(TableError::Io {
                source: ReadError::Io(e),
                ..
            }) => assert_eq!(e.kind(), std::io::ErrorKind::InvalidData, "{e}"),
            other => panic!("expected an InvalidData error, got {other:?}"),
        }
        let missing = read_text(Path::new("/nonexistent-marsnet/t.csv"));
        let msg = missing.map(|_| ()).map_err(|e| e.to_string());
        assert_eq!(
            msg,
            Err("cannot read `/nonexistent-marsnet/t.csv`".to_owned())
        );
        if Path::new("/dev/zero").exists() {
            let zero = read_text(Path::new("/dev/zero")).map(|t| t.len());
            assert!(
                matches!(
                    zero,
                    Err(TableError::Io {
                        source: ReadError::NotRegular { kind: "device" },
                        ..
                    })
                ),
                "/dev/zero is refused as a device, got {zero:?}"
            );
        }
    }
}

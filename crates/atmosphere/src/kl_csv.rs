//! CSV format of a [`KlModel`].
//!
//! ```text
//! # free comment lines (attribution, provenance) start with '#'; blank lines are ignored
//! # kl.basis = correlation
//! # kl.kept_fraction = 9.901234567e-1
//! # kl.total_variance = 1.560000000e2
//! # kl.eigenvalues = 3.9e1,2.1e1,...
//! altitude_m,mean_log_ratio,std_log_ratio,mode_000,mode_001,...,mode_093
//! -5000,1.2e-3,1.89e-2,4.1e-2,...
//! ```
//!
//! Metadata are comment lines of the form `# kl.<key> = <value>`; all four keys are required,
//! once each, and other `kl.` keys are errors:
//!
//! | key              | value                                                          |
//! |------------------|----------------------------------------------------------------|
//! | `basis`          | `correlation` or `covariance` ([`KlBasis`])                    |
//! | `kept_fraction`  | `Σ_{k<K} λ_k / tr C`, in `[0, 1]`                              |
//! | `total_variance` | `tr C`, ≥ 0                                                    |
//! | `eigenvalues`    | `λ_0, …, λ_{K−1}`, comma-separated, one per mode column (may be empty) |
//!
//! The table has one row per altitude (m, strictly increasing): the ensemble mean `m_i` and
//! standard deviation `s_i` of `ln(ρ/ρ̄)` and the mode components `φ_k,i`. The header must be
//! exactly `altitude_m,mean_log_ratio,std_log_ratio` followed by `mode_000 … mode_{K−1}`
//! (three-digit, 0-based). [`KlModel::to_csv_string`] writes altitudes in Rust's shortest
//! round-trip form and every other number with 10 significant digits; reading and re-writing
//! reproduces the text exactly. The text (and the comment lines holding the metadata) is split
//! by the shared reader [`marsnet_scenario::table`].

use std::fmt::Write as _;

use marsnet_scenario::table::{Columns, TableLayout, TextTable};

use crate::columns::{is_numbered_header, numbered};
use crate::error::AtmosphereError;
use crate::kl::{KlBasis, KlModel, KlParts};
use crate::rows::Rows;

/// Decimals of the mantissa written by [`KlModel::to_csv_string`] (10 significant digits).
pub const KL_CSV_MANTISSA_DECIMALS: usize = 9;

const FIXED_COLUMNS: [&str; 3] = ["altitude_m", "mean_log_ratio", "std_log_ratio"];
/// Prefix of the mode columns (`mode_000`, `mode_001`, …).
const MODE_PREFIX: &str = "mode_";
/// The Karhunen–Loève CSV layout for the shared table reader.
const LAYOUT: TableLayout = TableLayout::csv(
    "CSV",
    "`altitude_m,mean_log_ratio,std_log_ratio,mode_000,mode_001,...`",
);
const KEYS: [&str; 4] = ["basis", "kept_fraction", "total_variance", "eigenvalues"];

fn number(out: &mut String, value: f64) {
    let _ = write!(out, "{value:.KL_CSV_MANTISSA_DECIMALS$e}");
}

impl KlModel {
    /// The model in CSV (see [module docs](crate::kl_csv)), with one leading comment line
    /// naming the content. Prepend attribution comments as needed.
    pub fn to_csv_string(&self) -> String {
        let (n, kept) = (self.altitudes_m().len(), self.modes());
        let mut out = String::with_capacity(512 + (n + 1) * (kept + 3) * 18);
        let _ = writeln!(
            out,
            "# marsnet Karhunen-Loeve model of ln(rho/rho_mean): x = mean + c * sum_k \
             sqrt(lambda_k) xi_k mode_k, c = std (correlation basis) or 1 (covariance basis)"
        );
        let _ = writeln!(out, "# kl.basis = {}", self.basis().name());
        out.push_str("# kl.kept_fraction = ");
        number(&mut out, self.kept_fraction());
        out.push_str("\n# kl.total_variance = ");
        number(&mut out, self.total_variance());
        out.push_str("\n# kl.eigenvalues = ");
        for (k, &lambda) in self.eigenvalues().iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            number(&mut out, lambda);
        }
        out.push('\n');
        out.push_str(&FIXED_COLUMNS.join(","));
        for k in 0..kept {
            let _ = write!(out, ",{}", numbered(MODE_PREFIX, k));
        }
        out.push('\n');
        for (i, h) in self.altitudes_m().iter().enumerate() {
            let _ = write!(out, "{h}");
            for value in [self.mean_log_ratio()[i], self.std_log_ratio()[i]]
                .into_iter()
                .chain((0..kept).map(|k| self.mode(k)[i]))
            {
                out.push(',');
                number(&mut out, value);
            }
            out.push('\n');
        }
        out
    }

    /// Parses the CSV format (see [module docs](crate::kl_csv)); `source` names the file in
    /// errors, which give the 1-based line.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, AtmosphereError> {
        let table = TextTable::parse(text, source, LAYOUT)?;
        let meta = Metadata::parse(table.comments(), source)?;
        table.expect_header(|names| is_numbered_header(names, &FIXED_COLUMNS, MODE_PREFIX, 0))?;
        let kept = table.columns().len() - 3;
        if meta.eigenvalues.len() != kept {
            return Err(meta.error(
                source,
                3,
                format!(
                    "{} eigenvalues for {kept} mode columns",
                    meta.eigenvalues.len()
                ),
            ));
        }
        let Columns { lines, values } = table.all_numbers()?;
        let mut columns = values.into_iter();
        let [altitudes_m, mean, std] = std::array::from_fn(|_| columns.next().unwrap_or_default());
        Self::from_parts(
            &Rows::text(source, &lines),
            KlParts {
                basis: meta.basis,
                altitudes_m,
                mean,
                std,
                // One column per mode: concatenated, they are the mode-major storage.
                modes: columns.flatten().collect(),
                eigenvalues: meta.eigenvalues,
                kept_fraction: meta.kept_fraction,
                total_variance: meta.total_variance,
            },
        )
    }
}

/// The `# kl.<key> = <value>` comment lines.
struct Metadata {
    basis: KlBasis,
    kept_fraction: f64,
    total_variance: f64,
    eigenvalues: Vec<f64>,
    /// Line of each key, in [`KEYS`] order.
    lines: [usize; 4],
}

impl Metadata {
    fn error(&self, origin: &str, key: usize, problem: String) -> AtmosphereError {
        AtmosphereError::KlMetadata {
            origin: origin.to_owned(),
            key: KEYS[key],
            problem: format!("line {}: {problem}", self.lines[key]),
        }
    }

    /// Reads the metadata from the table's comment lines (`(line, text after '#')`).
    fn parse<'t>(
        comments: impl Iterator<Item = (usize, &'t str)>,
        origin: &str,
    ) -> Result<Self, AtmosphereError> {
        let mut values: [Option<(usize, &str)>; 4] = [None; 4];
        for (line, comment) in comments {
            let Some(entry) = comment.strip_prefix("kl.") else {
                continue;
            };
            let (key, value) = entry.split_once('=').unwrap_or((entry, ""));
            let (key, value) = (key.trim(), value.trim());
            let Some(k) = KEYS.iter().position(|&known| known == key) else {
                return Err(AtmosphereError::KlMetadata {
                    origin: origin.to_owned(),
                    key: "<key>",
                    problem: format!(
                        "line {line}: unknown key `kl.{key}`; known keys: {}",
                        KEYS.join(", ")
                    ),
                });
            };
            if let Some((first, _)) = values[k] {
                return Err(AtmosphereError::KlMetadata {
                    origin: origin.to_owned(),
                    key: KEYS[k],
                    problem: format!("line {line}: duplicate (first given on line {first})"),
                });
            }
            values[k] = Some((line, value));
        }
        let mut lines = [0; 4];
        let mut raw = [""; 4];
        for k in 0..4 {
            let Some((line, value)) = values[k] else {
                return Err(AtmosphereError::KlMetadata {
                    origin: origin.to_owned(),
                    key: KEYS[k],
                    problem: "missing".to_owned(),
                });
            };
            lines[k] = line;
            raw[k] = value;
        }
        let bad = |k: usize, problem: String| AtmosphereError::KlMetadata {
            origin: origin.to_owned(),
            key: KEYS[k],
            problem: format!("line {}: {problem}", lines[k]),
        };
        let basis = match raw[0] {
            "correlation" => KlBasis::Correlation,
            "covariance" => KlBasis::Covariance,
            other => {
                return Err(bad(
                    0,
                    format!("`{other}` is not `correlation` or `covariance`"),
                ));
            }
        };
        let scalar = |k: usize, low: f64, high: f64| {
            let v: f64 = raw[k]
                .parse()
                .map_err(|_| bad(k, format!("cannot parse `{}` as a number", raw[k])))?;
            if v.is_finite() && (low..=high).contains(&v) {
                Ok(v)
            } else {
                Err(bad(k, format!("{v} is not in [{low}, {high}]")))
            }
        };
        let kept_fraction = scalar(1, 0.0, 1.0)?;
        let total_variance = scalar(2, 0.0, f64::MAX)?;
        let eigenvalues = if raw[3].is_empty() {
            Vec::new()
        } else {
            raw[3]
                .split(',')
                .map(|t| {
                    let t = t.trim();
                    t.parse::<f64>()
                        .map_err(|_| bad(3, format!("cannot parse `{t}` as a number")))
                })
                .collect::<Result<Vec<f64>, _>>()?
        };
        Ok(Self {
            basis,
            kept_fraction,
            total_variance,
            eigenvalues,
            lines,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::PerturbationEnsemble;
    use crate::test_support::five_profiles;

    fn model(fraction: f64) -> KlModel {
        let e = PerturbationEnsemble::new(vec![-5000.0, 0.0, 1000.5, 3000.0], five_profiles())
            .unwrap_or_else(|e| panic!("{e}"));
        KlModel::fit(&e, fraction).unwrap_or_else(|e| panic!("{e}"))
    }

    fn close(got: f64, want: f64) -> bool {
        (got - want).abs() <= 5.000_001e-10 * want.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn round_trip_is_exact_to_the_printed_precision() {
        for fraction in [0.8, 1.0] {
            let m = model(fraction);
            let text = m.to_csv_string();
            let back =
                KlModel::from_csv_str(&text, "rt.csv").unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert_eq!(back.modes(), m.modes(), "modes");
            assert_eq!(back.basis(), m.basis(), "basis");
            assert_eq!(back.altitudes_m(), m.altitudes_m(), "altitudes");
            let pairs = [
                (back.kept_fraction(), m.kept_fraction()),
                (back.total_variance(), m.total_variance()),
            ];
            let arrays = [
                (back.mean_log_ratio(), m.mean_log_ratio()),
                (back.std_log_ratio(), m.std_log_ratio()),
                (back.eigenvalues(), m.eigenvalues()),
            ];
            for (got, want) in pairs.into_iter().chain(
                arrays
                    .iter()
                    .flat_map(|(a, b)| a.iter().copied().zip(b.iter().copied())),
            ) {
                assert!(close(got, want), "expected {want} to 10 digits, got {got}");
            }
            for k in 0..m.modes() {
                for (got, want) in back.mode(k).iter().zip(m.mode(k)) {
                    assert!(close(*got, *want), "mode {k}: expected {want}, got {got}");
                }
            }
            let again = back.to_csv_string();
            assert_eq!(again, text, "re-written text differs:\n{again}\nvs\n{text}");
        }
    }
}

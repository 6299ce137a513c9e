//! `--set key=value` overrides.
//!
//! The value is read as a TOML value (`1e-9`, `true`, `"text"`, `[1, 2]`); anything that does
//! not parse as one is taken as a bare string, so `--set atmosphere.table=marsgram2010-nominal`
//! works without quotes.

use std::str::FromStr;

use toml::{Table, Value};

/// One `key=value` override with a dotted key path.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The argument as given (for messages).
    pub arg: String,
    /// Key path, e.g. `["probe", "beta_kg_m2"]`.
    pub path: Vec<String>,
    /// The value.
    pub value: Value,
}

/// Why a `--set` argument is malformed or cannot be applied.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OverrideError {
    /// No `=` in the argument.
    #[error("`{arg}` is not of the form key=value (e.g. probe.beta_kg_m2=12)")]
    NotKeyValue {
        /// The argument as given.
        arg: String,
    },
    /// The key has an empty part (`a..b`, `.a`, `a.`, or nothing).
    #[error("`{key}` is not a valid dotted key")]
    InvalidKey {
        /// The key as given.
        key: String,
    },
    /// The value cannot be what the user meant.
    #[error("{why}")]
    BadValue {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        why: &'static str,
    },
    /// The override has no key path at all (an [`Override`] built by hand).
    #[error("empty key")]
    EmptyKey,
    /// A part of the key names a value where a table is needed.
    #[error("`{prefix}` is a value, not a table")]
    NotATable {
        /// The dotted key up to that value.
        prefix: String,
    },
    /// `array[selector]` names no element of the array (an index out of range, or no table
    /// whose `name` is the selector), or the array is not there.
    #[error("`{prefix}` names no element: {why}")]
    NoElement {
        /// The dotted key up to the selector.
        prefix: String,
        /// What is there instead.
        why: String,
    },
}

/// `name[selector]` as `(name, selector)`; `None` for a plain key part.
fn element_part(part: &str) -> Option<(&str, &str)> {
    let (name, rest) = part.split_once('[')?;
    let sel = rest.strip_suffix(']')?;
    (!name.is_empty() && !sel.is_empty()).then_some((name, sel))
}

/// The element of the array at `t[name]` that `sel` selects: an index (`tcm[0]`) or the table
/// whose `name` key is `sel` (`tcm[TCM-1]`).
fn element<'a>(
    t: &'a mut Table,
    name: &str,
    sel: &str,
    prefix: &str,
) -> Result<&'a mut Value, OverrideError> {
    let no = |why: String| OverrideError::NoElement {
        prefix: prefix.to_string(),
        why,
    };
    let Some(Value::Array(items)) = t.get_mut(name) else {
        return Err(no(format!(
            "`{name}` is not an array of tables in the scenario (an element can be set only where the file or embedded scenario lists the array)"
        )));
    };
    if let Ok(i) = sel.parse::<usize>() {
        let n = items.len();
        return items
            .get_mut(i)
            .ok_or_else(|| no(format!("index {i}, but `{name}` has {n} elements (0..{n})")));
    }
    let names: Vec<String> = items
        .iter()
        .filter_map(|v| v.get("name").and_then(Value::as_str).map(str::to_string))
        .collect();
    items
        .iter_mut()
        .find(|v| v.get("name").and_then(Value::as_str) == Some(sel))
        .ok_or_else(|| {
            no(format!(
                "no element of `{name}` is named `{sel}` (names: {})",
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ))
        })
}

impl Override {
    /// Parses `key=value`: the value as a TOML value (`1e-9`, `true`, `"text"`, `[1, 2]`), else
    /// as a bare string.
    pub fn new(arg: &str) -> Result<Self, OverrideError> {
        let (k, v) = arg
            .split_once('=')
            .ok_or_else(|| OverrideError::NotKeyValue {
                arg: arg.to_string(),
            })?;
        let path: Vec<String> = k.trim().split('.').map(|s| s.trim().to_string()).collect();
        if path.iter().any(|p| p.is_empty()) {
            return Err(OverrideError::InvalidKey { key: k.to_string() });
        }
        let v = v.trim();
        let bad = |why: &'static str| OverrideError::BadValue {
            arg: arg.to_string(),
            why,
        };
        if v.contains(['\n', '\r']) {
            return Err(bad("a value is one line (one --set per key)"));
        }
        let value = match format!("v = {v}").parse::<Table>() {
            Ok(mut t) if t.len() == 1 => {
                // A `#` comment would also swallow the closing bracket of `[v]`.
                if format!("v = [{v}]").parse::<Table>().is_err() {
                    return Err(bad(
                        "`#` starts a TOML comment here; quote the value if `#` belongs to it",
                    ));
                }
                t.remove("v").ok_or(bad("no value"))?
            }
            Ok(_) => return Err(bad("a value is one TOML value")),
            Err(_) if looks_numeric(v) => {
                return Err(bad(
                    "not a number TOML can hold: integers within ±9223372036854775807, finite \
                     floats (e.g. 12, -3.5, 1e-9)",
                ));
            }
            Err(_) => Value::String(v.to_string()),
        };
        Ok(Self {
            arg: arg.to_string(),
            path,
            value,
        })
    }

    /// Apply to a table, creating intermediate tables as needed.
    ///
    /// A key part `array[selector]` addresses one element of an array of tables: by index
    /// (`tcm[0]`) or by its `name` key (`tcm[TCM-1].time`).
    pub fn apply(&self, root: &mut Table) -> Result<(), OverrideError> {
        let mut t = root;
        let (last, parents) = self.path.split_last().ok_or(OverrideError::EmptyKey)?;
        for (i, p) in parents.iter().enumerate() {
            let prefix = || self.path[..=i].join(".");
            let entry = match element_part(p) {
                Some((name, sel)) => element(t, name, sel, &prefix())?,
                None => t
                    .entry(p.clone())
                    .or_insert_with(|| Value::Table(Table::new())),
            };
            t = entry
                .as_table_mut()
                .ok_or_else(|| OverrideError::NotATable { prefix: prefix() })?;
        }
        match element_part(last) {
            Some((name, sel)) => *element(t, name, sel, &self.key())? = self.value.clone(),
            None => {
                t.insert(last.clone(), self.value.clone());
            }
        }
        Ok(())
    }

    /// The dotted key.
    pub fn key(&self) -> String {
        self.path.join(".")
    }
}

/// Whether a value that is not TOML was meant as a number (digits, a sign, a point, an
/// exponent only), so it is refused rather than taken as a bare string.
fn looks_numeric(v: &str) -> bool {
    let body = v.strip_prefix(['+', '-']).unwrap_or(v);
    body.starts_with(|c: char| c.is_ascii_digit() || c == '.')
        && body
            .chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-' | '_'))
}

/// The message of [`Override::new`]'s error, for `clap` value parsers and `str::parse` (the
/// binary and the engine name `String` as the error type today; use [`Override::new`] for the
/// typed [`OverrideError`]).
impl FromStr for Override {
    type Err = String;

    fn from_str(arg: &str) -> Result<Self, String> {
        Self::new(arg).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn array_elements_by_name_and_index() {
        let mut t: Table = "[[tcm]]\nname = \"TCM-1\"\ntime = \"L+10d\"\n[[tcm]]\nname = \"TCM-2\"\ntime = \"L+60d\"\n"
            .parse()
            .expect("toml");
        Override::new("tcm[TCM-2].time=\"L+70d\"")
            .expect("o")
            .apply(&mut t)
            .expect("by name");
        Override::new("tcm[0].time=L+5d")
            .expect("o")
            .apply(&mut t)
            .expect("by index");
        let tcm = t["tcm"].as_array().expect("array");
        assert_eq!(tcm[0]["time"].as_str(), Some("L+5d"));
        assert_eq!(tcm[1]["time"].as_str(), Some("L+70d"));
        for (arg, needle) in [
            ("tcm[TCM-9].time=1", "names: TCM-1, TCM-2"),
            ("tcm[2].time=1", "has 2 elements"),
            ("gates[0].x=1", "not an array of tables"),
        ] {
            let e = Override::new(arg).expect("o").apply(&mut t).expect_err(arg);
            assert!(e.to_string().contains(needle), "{arg}: {e}");
        }
    }

    use super::*;

    #[test]
    fn parses_typed_and_bare_values() {
        let o: Override = "probe.beta_kg_m2=12.5".parse().expect("valid");
        assert_eq!(o.path, vec!["probe", "beta_kg_m2"]);
        assert_eq!(o.value, Value::Float(12.5));
        let o: Override = "atmosphere.table=marsgram2010-nominal"
            .parse()
            .expect("valid");
        assert_eq!(o.value, Value::String("marsgram2010-nominal".into()));
        let o: Override = "sweep.vj_cm_s=[5, 10]".parse().expect("valid");
        assert!(matches!(o.value, Value::Array(_)));
        assert_eq!(
            ["novalue", "a..b=1"].map(Override::new),
            [
                Err(OverrideError::NotKeyValue {
                    arg: "novalue".into()
                }),
                Err(OverrideError::InvalidKey { key: "a..b".into() }),
            ]
        );
        assert_eq!(
            "novalue".parse::<Override>(),
            Err("`novalue` is not of the form key=value (e.g. probe.beta_kg_m2=12)".into())
        );
    }

    /// Issue 20 items 11 and 12: values that used to be cut, truncated or misread.
    #[test]
    fn refuses_second_lines_comments_and_numbers_out_of_range() {
        for (arg, why) in [
            ("mc.trials=4\nprobe.beta_kg_m2=99", "one line"),
            ("probe.beta_kg_m2=12#x", "comment"),
            ("probe.beta_kg_m2=[1, 2] # x", "comment"),
            ("mc.seed=9223372036854775808", "within ±9223372036854775807"),
            ("probe.beta_kg_m2=1e400", "finite"),
            ("probe.beta_kg_m2=1.2.3", "not a number TOML can hold"),
        ] {
            let e = Override::new(arg).expect_err(arg).to_string();
            assert!(e.contains(why), "{arg}: {e}");
        }
        for (arg, value) in [
            ("name=\"a#b\"", Value::String("a#b".into())),
            ("name=probe#1", Value::String("probe#1".into())),
            ("mc.seed=9223372036854775807", Value::Integer(i64::MAX)),
            ("x=-1_000", Value::Integer(-1000)),
            (
                "t=2018-11-26",
                Value::Datetime("2018-11-26".parse().expect("date")),
            ),
        ] {
            assert_eq!(Override::new(arg).expect(arg).value, value, "{arg}");
        }
    }

    #[test]
    fn apply_creates_tables_and_refuses_to_descend_into_values() {
        let mut root = Table::new();
        let o = Override::new("a.b.c=1").expect("valid");
        o.apply(&mut root).expect("applies");
        assert_eq!(root["a"]["b"]["c"], Value::Integer(1));
        let o = Override::new("a.b.c.d=2").expect("valid");
        assert_eq!(
            o.apply(&mut root),
            Err(OverrideError::NotATable {
                prefix: "a.b.c".into()
            })
        );
        let empty = Override {
            arg: String::new(),
            path: Vec::new(),
            value: Value::Integer(0),
        };
        assert_eq!(empty.apply(&mut root), Err(OverrideError::EmptyKey));
    }
}

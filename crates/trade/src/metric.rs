//! Metric paths into a run's summary.json `results`: `total_dv_m_s.p99`,
//! `tcms[TCM-6].delivery.sigma_fpa_deg`, `assets[0].min_margin_db`.

use std::str::FromStr;

use serde_json::Value;

/// One step of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    /// An object key.
    Key(String),
    /// An array element by index.
    Index(usize),
    /// The array element whose `name` is this.
    Named(String),
}

/// A parsed metric path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetricPath {
    text: String,
    steps: Vec<Step>,
}

/// A path that does not parse, or a value that is not there or not a number.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MetricError {
    /// The path is malformed.
    #[error(
        "`{path}` is not a metric path ({why}); write keys.with.dots, [0] for an element, [NAME] for the element named NAME"
    )]
    Syntax {
        /// The path.
        path: String,
        /// What is wrong.
        why: &'static str,
    },
    /// The path leads nowhere in the results.
    #[error("metric `{path}`: {why}")]
    Missing {
        /// The path.
        path: String,
        /// Where it stopped and what was there.
        why: String,
    },
}

impl FromStr for MetricPath {
    type Err = MetricError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why| MetricError::Syntax {
            path: s.to_string(),
            why,
        };
        let mut steps = Vec::new();
        for part in s.trim().split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => part.split_at(i),
                None => (part, ""),
            };
            if key.is_empty() && (steps.is_empty() || rest.is_empty()) {
                return Err(bad("an empty key"));
            }
            if !key.is_empty() {
                steps.push(Step::Key(key.to_string()));
            }
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(|| bad("a `[` without `]`"))?;
                let sel = &rest[1..close];
                if sel.is_empty() {
                    return Err(bad("an empty `[]`"));
                }
                steps.push(match sel.parse::<usize>() {
                    Ok(i) => Step::Index(i),
                    Err(_) => Step::Named(sel.to_string()),
                });
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(bad("text after `]` (use a `.` before the next key)"));
                }
            }
        }
        Ok(Self {
            text: s.trim().to_string(),
            steps,
        })
    }
}

impl MetricPath {
    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The value at this path in `results`: a number, or a boolean as 0/1; `null` (a value
    /// the analysis could not form) as NaN.
    ///
    /// # Errors
    /// [`MetricError::Missing`] naming where the path stopped and what keys were there.
    pub fn get(&self, results: &Value) -> Result<f64, MetricError> {
        let mut v = results;
        let mut walked = String::new();
        let missing = |why: String| MetricError::Missing {
            path: self.text.clone(),
            why,
        };
        for step in &self.steps {
            let here = if walked.is_empty() {
                "results".to_string()
            } else {
                walked.clone()
            };
            v = match (step, v) {
                (Step::Key(k), Value::Object(m)) => {
                    walked = if walked.is_empty() {
                        k.clone()
                    } else {
                        format!("{walked}.{k}")
                    };
                    m.get(k).ok_or_else(|| {
                        missing(format!(
                            "`{here}` has no key `{k}` (its keys: {})",
                            m.keys().cloned().collect::<Vec<_>>().join(", ")
                        ))
                    })?
                }
                (Step::Index(i), Value::Array(a)) => {
                    walked.push_str(&format!("[{i}]"));
                    a.get(*i)
                        .ok_or_else(|| missing(format!("`{here}` has {} elements", a.len())))?
                }
                (Step::Named(n), Value::Array(a)) => {
                    walked.push_str(&format!("[{n}]"));
                    let names: Vec<&str> = a
                        .iter()
                        .filter_map(|e| e.get("name").and_then(Value::as_str))
                        .collect();
                    a.iter()
                        .find(|e| e.get("name").and_then(Value::as_str) == Some(n))
                        .ok_or_else(|| {
                            missing(format!(
                                "no element of `{here}` is named `{n}` (names: {})",
                                if names.is_empty() {
                                    "none".to_string()
                                } else {
                                    names.join(", ")
                                }
                            ))
                        })?
                }
                (_, other) => {
                    return Err(missing(format!("`{here}` is {}", kind(other))));
                }
            };
        }
        match v {
            Value::Number(n) => n.as_f64().ok_or_else(|| missing("not a number".into())),
            Value::Bool(b) => Ok(if *b { 1.0 } else { 0.0 }),
            Value::Null => Ok(f64::NAN),
            other => Err(missing(format!(
                "`{}` is {}, not a number",
                self.text,
                kind(other)
            ))),
        }
    }
}

fn kind(v: &Value) -> String {
    match v {
        Value::Object(m) => format!(
            "a table (keys: {})",
            m.keys().cloned().collect::<Vec<_>>().join(", ")
        ),
        Value::Array(a) => format!("an array of {} elements", a.len()),
        Value::String(s) => format!("the text {s:?}"),
        Value::Number(_) => "a number".into(),
        Value::Bool(_) => "a boolean".into(),
        Value::Null => "null".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_walk_keys_indices_and_names() {
        let r = serde_json::json!({
            "total_dv_m_s": {"p99": 46.5},
            "tcms": [{"name": "TCM-1", "dv": {"p99": 20.0}}, {"name": "TCM-6", "dv": {"p99": 0.5}}],
            "met": true,
            "none": null,
        });
        let get = |p: &str| p.parse::<MetricPath>().expect(p).get(&r);
        assert_eq!(get("total_dv_m_s.p99"), Ok(46.5));
        assert_eq!(get("tcms[TCM-6].dv.p99"), Ok(0.5));
        assert_eq!(get("tcms[0].dv.p99"), Ok(20.0));
        assert_eq!(get("met"), Ok(1.0));
        assert!(get("none").expect("null").is_nan());
        let e = get("tcms[TCM-9].dv").expect_err("no such name").to_string();
        assert!(e.contains("names: TCM-1, TCM-6"), "{e}");
        let e = get("total_dv_m_s.p98").expect_err("no key").to_string();
        assert!(e.contains("its keys: p99"), "{e}");
        let e = get("tcms").expect_err("array").to_string();
        assert!(e.contains("an array of 2"), "{e}");
        for bad in ["", "a..b", "a[", "a[]", "a[0]b", ".a"] {
            assert!(bad.parse::<MetricPath>().is_err(), "{bad}");
        }
    }
}

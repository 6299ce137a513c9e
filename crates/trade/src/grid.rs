//! The grid of a trade: each varied key's values and the points, row-major (the first key
//! varies slowest).

use marsnet_scenario::Override;

use crate::scenario::{TradeScenario, Vary};

/// One varied key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The scenario key.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<toml::Value>,
}

impl Param {
    /// The values of `v`: the list as given, or the range `from + (to − from)·i/(count − 1)`.
    pub fn of(v: &Vary) -> Self {
        let values = match (&v.values, v.from, v.to, v.count) {
            (Some(values), ..) => values.clone(),
            (None, Some(from), Some(to), Some(count)) => (0..count)
                .map(|i| {
                    let x = if count <= 1 {
                        from
                    } else if i + 1 == count {
                        to
                    } else {
                        from + (to - from) * (i as f64) / ((count - 1) as f64)
                    };
                    toml::Value::Float(x)
                })
                .collect(),
            _ => Vec::new(),
        };
        Self {
            key: v.key.clone(),
            values,
        }
    }

    /// Whether every value is a number (so the key can be an axis of a plot).
    pub fn numeric(&self) -> Option<Vec<f64>> {
        self.values
            .iter()
            .map(|v| match v {
                toml::Value::Float(x) => Some(*x),
                toml::Value::Integer(i) => Some(*i as f64),
                _ => None,
            })
            .collect()
    }
}

/// Every point of a trade.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The varied keys, in the order given.
    pub params: Vec<Param>,
}

impl Grid {
    /// The grid of `t`.
    pub fn of(t: &TradeScenario) -> Self {
        Self {
            params: t.vary.iter().map(Param::of).collect(),
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.params.iter().map(|p| p.values.len()).product()
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value index of each key at point `p` (row-major: the last key varies fastest).
    pub fn indices(&self, p: usize) -> Vec<usize> {
        let mut rest = p;
        let mut out = vec![0; self.params.len()];
        for (j, param) in self.params.iter().enumerate().rev() {
            let n = param.values.len().max(1);
            out[j] = rest % n;
            rest /= n;
        }
        out
    }

    /// The values of point `p`, one per key.
    pub fn values(&self, p: usize) -> Vec<&toml::Value> {
        self.indices(p)
            .into_iter()
            .zip(&self.params)
            .map(|(i, param)| &param.values[i])
            .collect()
    }

    /// The overrides of point `p`: `key=value` for each key, as `--set` takes them.
    ///
    /// # Errors
    /// A key that `--set` cannot take (the message names it).
    pub fn overrides(&self, p: usize) -> Result<Vec<Override>, String> {
        self.params
            .iter()
            .zip(self.values(p))
            .map(|(param, v)| {
                let arg = format!("{}={}", param.key, inline(v));
                Override::new(&arg).map_err(|e| format!("vary `{}`: {e}", param.key))
            })
            .collect()
    }
}

/// A value as a one-line TOML literal.
pub fn inline(v: &toml::Value) -> String {
    v.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(key: &str, from: f64, to: f64, count: u64) -> Vary {
        Vary {
            key: key.into(),
            from: Some(from),
            to: Some(to),
            count: Some(count),
            ..Vary::default()
        }
    }

    #[test]
    fn ranges_include_both_ends_and_points_are_row_major() {
        let a = Param::of(&range("a", 0.0, 1.0, 5));
        assert_eq!(
            a.numeric().expect("numbers"),
            vec![0.0, 0.25, 0.5, 0.75, 1.0]
        );
        assert_eq!(
            Param::of(&range("a", 2.0, 9.0, 1)).numeric(),
            Some(vec![2.0])
        );
        let g = Grid {
            params: vec![
                a,
                Param {
                    key: "b".into(),
                    values: vec!["x".into(), "y".into(), "z".into()],
                },
            ],
        };
        assert_eq!(g.len(), 15);
        assert_eq!(g.indices(0), vec![0, 0]);
        assert_eq!(g.indices(4), vec![1, 1]);
        assert_eq!(g.indices(14), vec![4, 2]);
        let o = g.overrides(5).expect("overrides");
        assert_eq!(o[0].arg, "a=0.25");
        assert_eq!(o[1].arg, "b=\"z\"");
        assert_eq!(o[1].value, toml::Value::String("z".into()));
    }
}

//! Layered loading: defaults ← file ← overrides, then validation.

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;
use toml::{Table, Value};

use crate::embedded::embedded;
use crate::error::ScenarioError;
use crate::locate::{key_on_line, line_of_key, line_of_offset};
use crate::overrides::Override;
use crate::read::read_text_capped;
use crate::table::MAX_TABLE_FILE_BYTES;
use crate::validate::Validate;

/// Where a scenario's text came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A file given with `--config`.
    File(PathBuf),
    /// An embedded scenario by name.
    Embedded(String),
    /// Text composed by the caller (a trade described on the command line), with a name for
    /// messages.
    Text(String),
}

/// Scenario text and its origin.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// Where it came from.
    pub origin: Origin,
    /// The TOML text.
    pub text: String,
}

impl Source {
    /// Read a scenario file (at most [`MAX_TABLE_FILE_BYTES`]).
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let text =
            read_text_capped(path, MAX_TABLE_FILE_BYTES).map_err(|source| ScenarioError::Io {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(Self {
            origin: Origin::File(path.to_path_buf()),
            text,
        })
    }

    /// An embedded scenario, checked to belong to `command` (e.g. `"target"`).
    pub fn embedded(name: &str, command: &str) -> Result<Self, ScenarioError> {
        let e = embedded(name)?;
        if e.command != command {
            return Err(ScenarioError::WrongCommand {
                name: name.to_string(),
                command: e.command.to_string(),
                wanted: command.to_string(),
            });
        }
        Ok(Self {
            origin: Origin::Embedded(name.to_string()),
            text: e.text.to_string(),
        })
    }

    /// Scenario text composed by the caller, named `name` in messages.
    pub fn from_text(name: &str, text: String) -> Self {
        Self {
            origin: Origin::Text(name.to_string()),
            text,
        }
    }

    /// The name used in messages and outputs: the path, or the embedded name.
    pub fn name(&self) -> String {
        match &self.origin {
            Origin::File(p) => p.display().to_string(),
            Origin::Embedded(n) | Origin::Text(n) => n.clone(),
        }
    }
}

/// A loaded, validated scenario.
#[derive(Debug, Clone)]
pub struct Loaded<T> {
    /// The scenario.
    pub scenario: T,
    /// The fully resolved scenario (defaults + file + overrides) as TOML.
    pub resolved_toml: String,
    /// The source's name.
    pub name: String,
    /// Directory that relative paths inside the scenario were resolved against (see
    /// [`Validate::resolve_paths`]): the scenario file's directory for `--config`, the working
    /// directory for embedded scenarios (absolute).
    pub base_dir: PathBuf,
}

/// The non-negative integer at the dotted `key` (`mc.trials`) of a scenario as it serialises;
/// `None` when the key is absent, holds anything else, or the scenario does not serialise to
/// a TOML table.
pub fn unsigned_at<T: Serialize>(scenario: &T, key: &str) -> Option<u64> {
    let root = Table::try_from(scenario).ok()?;
    let mut parts = key.split('.');
    let last = parts.next_back()?;
    let mut t = &root;
    for p in parts {
        t = t.get(p)?.as_table()?;
    }
    u64::try_from(t.get(last)?.as_integer()?).ok()
}

fn file_error(source: &Source, err: &toml::de::Error) -> ScenarioError {
    let at = err.span().map(|s| line_of_offset(&source.text, s.start));
    // Text the caller composed has no lines the user wrote: name the key only.
    let composed = matches!(source.origin, Origin::Text(_));
    ScenarioError::File {
        origin: source.name(),
        line: at.filter(|_| !composed),
        key: at.and_then(|l| key_on_line(&source.text, l)),
        message: err.message().trim().to_string(),
    }
}

/// Load the embedded scenario `name` of `command` with `--set`-style overrides given as text
/// (`"mc.trials=8"`), as the command line would: for trade studies, bindings and tests.
///
/// # Errors
/// [`ScenarioError`]: an unknown name, a malformed override, or what [`load`] refuses.
pub fn load_embedded<T>(
    name: &str,
    command: &str,
    sets: &[&str],
) -> Result<Loaded<T>, ScenarioError>
where
    T: DeserializeOwned + Serialize + Validate,
{
    let overrides = sets
        .iter()
        .map(|s| {
            Override::new(s).map_err(|e| ScenarioError::Override {
                arg: (*s).to_string(),
                message: e.to_string(),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    load(&Source::embedded(name, command)?, &overrides)
}

/// Load `T` from `source` with `overrides` applied in order, then validate it.
pub fn load<T>(source: &Source, overrides: &[Override]) -> Result<Loaded<T>, ScenarioError>
where
    T: DeserializeOwned + Serialize + Validate,
{
    let mut table: Table = toml::from_str(&source.text).map_err(|e| file_error(source, &e))?;
    let mut scenario: T = toml::from_str(&source.text).map_err(|e| file_error(source, &e))?;
    // What the file alone gets wrong: a problem not in this list comes from the overrides even
    // where its key is not an overridden one (a cross-key check, a nested table).
    let file_problems = if overrides.is_empty() {
        Vec::new()
    } else {
        scenario.validate()
    };
    for o in overrides {
        o.apply(&mut table).map_err(|e| ScenarioError::Override {
            arg: o.arg.clone(),
            message: e.to_string(),
        })?;
        scenario = Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Override {
                arg: o.arg.clone(),
                message: e.message().trim().to_string(),
            })?;
    }
    // One rule for every path key, before validation (which checks that files exist): a
    // relative path is relative to the scenario file's folder, or to the working directory for
    // an embedded scenario; it is written absolute into the resolved config.toml.
    let base_dir = match &source.origin {
        Origin::File(p) => p.parent().map(Path::to_path_buf).unwrap_or_default(),
        Origin::Embedded(_) | Origin::Text(_) => PathBuf::new(),
    };
    let base_dir = if base_dir.as_os_str().is_empty() {
        std::env::current_dir().unwrap_or(base_dir)
    } else {
        std::path::absolute(&base_dir).unwrap_or(base_dir)
    };
    scenario.resolve_paths(&base_dir);
    let problems = scenario.validate();
    if !problems.is_empty() {
        let lines = problems
            .iter()
            .map(|p| {
                let last_override = overrides.iter().rev().find(|o| {
                    let k = o.key();
                    p.key == k
                        || p.key.starts_with(&format!("{k}."))
                        || p.key.starts_with(&format!("{k}["))
                });
                let from_overrides = !overrides.is_empty() && !file_problems.contains(p);
                match last_override {
                    Some(o) => format!("--set {}: key `{}`: {}", o.arg, p.key, p.message),
                    None if from_overrides => format!(
                        "key `{}` (after {}): {}",
                        p.key,
                        overrides
                            .iter()
                            .map(|o| format!("--set {}", o.arg))
                            .collect::<Vec<_>>()
                            .join(", "),
                        p.message
                    ),
                    // Text the caller composed (a trade's flags) has no lines the user wrote.
                    None if matches!(source.origin, Origin::Text(_)) => {
                        format!("{}: key `{}`: {}", source.name(), p.key, p.message)
                    }
                    None => match line_of_key(&source.text, &p.key) {
                        Some(l) => format!(
                            "scenario `{}`, line {l}, key `{}`: {}",
                            source.name(),
                            p.key,
                            p.message
                        ),
                        None => format!(
                            "scenario `{}`, key `{}` (default value): {}",
                            source.name(),
                            p.key,
                            p.message
                        ),
                    },
                }
            })
            .collect();
        return Err(ScenarioError::Invalid(lines));
    }
    let resolved_toml =
        toml::to_string(&scenario).map_err(|e| ScenarioError::Serialize(e.to_string()))?;
    Ok(Loaded {
        scenario,
        resolved_toml,
        name: source.name(),
        base_dir,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Checks, Invalid, Rule};
    use serde::Deserialize;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    #[serde(default, deny_unknown_fields)]
    struct Probe {
        beta_kg_m2: f64,
        name: String,
    }
    impl Default for Probe {
        fn default() -> Self {
            Self {
                beta_kg_m2: 10.0,
                name: "p".into(),
            }
        }
    }
    #[derive(Debug, Serialize, Deserialize, PartialEq, Default)]
    #[serde(default, deny_unknown_fields)]
    struct Sc {
        probe: Probe,
    }
    impl Validate for Sc {
        fn validate(&self) -> Vec<Invalid> {
            let mut v = Vec::new();
            let mut c = Checks::new(&mut v);
            c.check(
                "probe.beta_kg_m2",
                self.probe.beta_kg_m2,
                Rule::positive("finite and > 0"),
            );
            if self.probe.name == "heavy" {
                // A cross-key check: the name decides what the ballistic coefficient may be.
                let heavy = Rule::at_least(100.0, "at least 100 for a heavy probe");
                c.check("probe.beta_kg_m2", self.probe.beta_kg_m2, heavy);
            }
            v
        }
    }

    fn src(text: &str) -> Source {
        Source {
            origin: Origin::File("my.toml".into()),
            text: text.into(),
        }
    }

    #[test]
    fn defaults_file_and_overrides_layer() {
        let l: Loaded<Sc> = load(&src("[probe]\nname = \"x\"\n"), &[]).expect("loads");
        assert_eq!(
            l.scenario.probe,
            Probe {
                beta_kg_m2: 10.0,
                name: "x".into()
            }
        );
        let o: Override = "probe.beta_kg_m2=12".parse().expect("valid");
        let l: Loaded<Sc> = load(&src("[probe]\nbeta_kg_m2 = 11.0\n"), &[o]).expect("loads");
        assert_eq!(l.scenario.probe.beta_kg_m2, 12.0);
        assert!(
            l.resolved_toml.contains("beta_kg_m2 = 12.0"),
            "{}",
            l.resolved_toml
        );
    }

    #[test]
    fn file_errors_name_line_key_and_what_is_allowed() {
        let cases: [(&str, &[&str]); 3] = [
            (
                "[probe]\n\nbta_kg_m2 = 11.0\n",
                &["my.toml", "line 3", "bta_kg_m2", "beta_kg_m2", "expected"],
            ),
            (
                "[probe]\nbeta_kg_m2 = \"ten\"\n",
                &["line 2", "key `beta_kg_m2`"],
            ),
            (
                "[probe]\nbeta_kg_m2 = -1.0\n",
                &["line 2", "probe.beta_kg_m2", "> 0"],
            ),
        ];
        for (text, needles) in cases {
            let m = load::<Sc>(&src(text), &[])
                .expect_err("must fail")
                .to_string();
            for n in needles {
                assert!(m.contains(n), "{text:?}: expected `{n}` in: {m}");
            }
        }
    }

    #[test]
    fn override_errors_name_the_argument() {
        for (arg, start) in [
            ("probe.beta_kg_m2=-3", "--set probe.beta_kg_m2=-3"),
            ("probe.nope=1", "--set probe.nope=1: unknown field `nope`"),
            (
                "probe.beta_kg_m2.x=1",
                "--set probe.beta_kg_m2.x=1: `probe.beta_kg_m2` is a value, not a table",
            ),
        ] {
            let o: Override = arg.parse().expect("valid");
            let m = load::<Sc>(&src("[probe]\nbeta_kg_m2 = 1.0\n"), &[o])
                .expect_err("must fail")
                .to_string();
            assert!(m.starts_with(start), "{arg}: expected `{start}…`, got: {m}");
        }
    }

    /// Issue 20 item 12: a problem that only the overrides cause is blamed on them, not on the
    /// file's line of the key.
    #[test]
    fn a_cross_key_problem_caused_by_a_set_names_the_set() {
        let o: Override = "probe.name=heavy".parse().expect("valid");
        let file = src("[probe]\nbeta_kg_m2 = 1.0\n");
        let m = load::<Sc>(&file, &[o]).expect_err("must fail").to_string();
        assert!(
            m.contains(
                "key `probe.beta_kg_m2` (after --set probe.name=heavy): must be at least 100"
            ),
            "{m}"
        );
        assert!(!m.contains("line 2"), "{m}");
        let file = src("[probe]\nbeta_kg_m2 = 1.0\nname = \"heavy\"\n");
        let o: Override = "probe.name=heavy".parse().expect("valid");
        let m = load::<Sc>(&file, &[o]).expect_err("must fail").to_string();
        assert!(
            m.contains("line 2"),
            "the file's own problem keeps its line: {m}"
        );
    }

    #[test]
    fn scenario_files_are_read_up_to_the_cap() {
        let e = Source::from_path(Path::new("/nonexistent-marsnet/s.toml")).expect_err("missing");
        assert!(
            matches!(e, ScenarioError::Io { .. }) && e.to_string().contains("s.toml"),
            "{e}"
        );
        // A file over the cap (sparse: its size is all there is), and an endless device.
        let dir = tempfile::tempdir().expect("tempdir");
        let big = dir.path().join("big.toml");
        std::fs::File::create(&big)
            .and_then(|f| f.set_len(MAX_TABLE_FILE_BYTES + 1))
            .expect("sparse file");
        let mut cases = vec![(big, "more than 67108864 bytes")];
        if Path::new("/dev/zero").exists() {
            cases.push(("/dev/zero".into(), "not a regular file (a device)"));
        }
        for (path, wanted) in cases {
            let e = Source::from_path(&path).expect_err("refused");
            let cause = std::error::Error::source(&e).map(ToString::to_string);
            assert!(
                cause.as_ref().is_some_and(|c| c.contains(wanted)),
                "{e}: {cause:?}"
            );
        }
    }

    #[test]
    fn unsigned_at_reads_dotted_integer_keys_only() {
        #[derive(Serialize)]
        struct Mc {
            trials: u64,
            beta: f64,
        }
        #[derive(Serialize)]
        struct Top {
            mc: Mc,
            seed: u64,
        }
        let t = Top {
            mc: Mc {
                trials: 300,
                beta: 1.5,
            },
            seed: 7,
        };
        assert_eq!(unsigned_at(&t, "mc.trials"), Some(300));
        assert_eq!(unsigned_at(&t, "seed"), Some(7));
        // A float, a missing key, a table and a path through a value are not counts.
        for key in ["mc.beta", "mc.samples", "mc", "seed.x", ""] {
            assert_eq!(unsigned_at(&t, key), None, "{key}");
        }
    }
}

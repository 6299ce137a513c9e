//! The hostile-input property suite (issue 20): random mutations of every embedded scenario
//! (a key deleted, retyped, set to NaN, ±inf, huge, tiny, negative; a line duplicated; the
//! text cut), of `--set` strings, of the CSV tables (atmosphere, antenna patterns) and of shard
//! folders. Every run must end with exit 0, 1 or 2 (never a panic, never a hang), a failed run
//! leaves no output folder, and nothing is written outside `--out`.
//!
//! Case counts are bounded so the suite runs in well under 3 minutes on 2 cores; each property
//! draws from a fixed seed (proptest's deterministic runner), so a failure reproduces.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Longest a mutated run may take before it counts as a hang.
const HANG: Duration = Duration::from_secs(90);

/// A deterministic runner with `cases` cases and little shrinking (each case is a process).
fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        max_shrink_iters: 16,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]))
}

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every leaf (non-table, non-array-of-tables value) of `v`, as a path.
fn leaves(v: &toml::Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        toml::Value::Table(t) => {
            for (k, child) in t {
                path.push(Step::Key(k.clone()));
                leaves(child, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) if a.iter().any(toml::Value::is_table) => {
            for (i, child) in a.iter().enumerate() {
                path.push(Step::Index(i));
                leaves(child, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

/// The value at `path`, to edit in place.
fn at<'a>(root: &'a mut toml::Value, path: &[Step]) -> &'a mut toml::Value {
    path.iter().fold(root, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// Values that break assumptions: non-finite, huge, tiny, negative, of another type.
fn hostile_value() -> impl Strategy<Value = toml::Value> {
    use toml::Value as V;
    prop_oneof![
        Just(V::Float(f64::NAN)),
        Just(V::Float(f64::INFINITY)),
        Just(V::Float(f64::NEG_INFINITY)),
        Just(V::Float(1e308)),
        Just(V::Float(-1e308)),
        Just(V::Float(1e-300)),
        Just(V::Float(-0.0)),
        Just(V::Float(1e12)),
        Just(V::Integer(0)),
        Just(V::Integer(-1)),
        Just(V::Integer(i64::MAX)),
        Just(V::Integer(i64::MIN)),
        Just(V::String(String::new())),
        Just(V::String("x".into())),
        Just(V::Boolean(true)),
        Just(V::Array(Vec::new())),
        Just(V::Array(vec![V::Float(1e308); 3])),
        Just(V::Table(toml::Table::new())),
        (-1e6_f64..1e6).prop_map(V::Float),
    ]
}

/// A mutation of a scenario text.
#[derive(Debug, Clone)]
enum Mutation {
    /// Delete the leaf with this index (modulo the leaf count).
    Delete(usize),
    /// Replace the leaf with this value.
    Replace(usize, toml::Value),
    /// Duplicate the line with this index (modulo the line count): a duplicate key.
    DuplicateLine(usize),
    /// Cut the text at this fraction of its length.
    Truncate(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => any::<usize>().prop_map(Mutation::Delete),
        6 => (any::<usize>(), hostile_value()).prop_map(|(i, v)| Mutation::Replace(i, v)),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (0.0..1.0_f64).prop_map(Mutation::Truncate),
    ]
}

/// `text` (a valid scenario) with `m` applied.
fn mutate(text: &str, m: &Mutation) -> String {
    let mut root = toml::Value::Table(toml::from_str(text).expect("embedded scenario parses"));
    let mut all = Vec::new();
    leaves(&root, &mut Vec::new(), &mut all);
    match m {
        Mutation::Delete(i) | Mutation::Replace(i, _) if !all.is_empty() => {
            let path = &all[i % all.len()];
            let (last, parent) = path.split_last().expect("a leaf has a path");
            let holder = at(&mut root, parent);
            match (m, last) {
                (Mutation::Delete(_), Step::Key(k)) => {
                    holder.as_table_mut().map(|t| t.remove(k));
                }
                (Mutation::Delete(_), Step::Index(i)) => {
                    holder.as_array_mut().map(|a| a.remove(*i));
                }
                (Mutation::Replace(_, v), _) => *at(holder, std::slice::from_ref(last)) = v.clone(),
                _ => {}
            }
            toml::to_string(&root).expect("serialises")
        }
        Mutation::DuplicateLine(i) => {
            let lines: Vec<&str> = text.lines().collect();
            let k = i % lines.len();
            let mut out: Vec<&str> = lines[..=k].to_vec();
            out.extend(&lines[k..]);
            out.join("\n")
        }
        Mutation::Truncate(f) => {
            let mut cut = (text.len() as f64 * f) as usize;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        _ => text.to_string(),
    }
}

/// What a run did.
struct Outcome {
    code: Option<i32>,
    stderr: String,
}

/// Run the binary in `cwd`, killing it after [`HANG`].
fn run(args: &[&str], cwd: &Path) -> Outcome {
    let mut child = common::spawn(args, cwd);
    let started = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        if started.elapsed() > HANG {
            let _ = child.kill();
            let _ = child.wait();
            return Outcome {
                code: None,
                stderr: format!("killed after {HANG:?} (a hang)"),
            };
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out = child.wait_with_output().expect("output");
    Outcome {
        code: out.status.code(),
        stderr: common::text(&out.stderr),
    }
}

/// The invariants of every run into `cwd/out`: exit 0/1/2 without a panic; `out` exists with a
/// summary exactly when the run succeeded; `cwd` holds nothing else the run wrote.
fn check_run(o: &Outcome, cwd: &Path, inputs: &[&str], what: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        matches!(o.code, Some(0..=2)) && !o.stderr.contains("panicked"),
        "{what}: exit {:?}: {}",
        o.code,
        o.stderr
    );
    let out = cwd.join("out");
    prop_assert_eq!(
        o.code == Some(0),
        out.join("summary.json").is_file(),
        "{}: exit {:?} but out/summary.json {}: {}",
        what,
        o.code,
        out.exists(),
        o.stderr
    );
    let mut extra: Vec<String> = std::fs::read_dir(cwd)
        .expect("read")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n != "out" && !inputs.contains(&n.as_str()))
        .collect();
    extra.sort();
    prop_assert!(extra.is_empty(), "{what}: left {extra:?}");
    Ok(())
}

/// `cases` mutations of the embedded scenario `name`, each run as `command` (with `extra`).
fn scenario_property(name: &str, command: &[&str], cases: u32) {
    let text = marsnet_scenario::embedded(name).expect("embedded").text;
    let codes = std::sync::Mutex::new([0_u32; 3]);
    runner(cases)
        .run(&mutation(), |m| {
            let tmp = tempfile::tempdir().expect("tempdir");
            let mutated = mutate(text, &m);
            std::fs::write(tmp.path().join("s.toml"), &mutated).expect("write");
            let mut args = vec!["-q"];
            args.extend(command);
            args.extend(["--config", "s.toml", "--out", "out"]);
            let o = run(&args, tmp.path());
            check_run(
                &o,
                tmp.path(),
                &["s.toml"],
                &format!("{command:?} with {m:?}"),
            )?;
            if let Some(c @ 0..=2) = o.code {
                codes.lock().expect("tally")[c as usize] += 1;
            }
            Ok(())
        })
        .expect("property holds");
    // Not vacuous: some mutations are accepted and run, some are refused as input.
    let [ok, _, refused] = *codes.lock().expect("tally");
    println!("{name} {command:?}: {cases} mutations, exit 0: {ok}, exit 2: {refused}");
    assert!(
        ok > 0 && refused > 0,
        "{name} {command:?}: exit 0 {ok} times, exit 2 {refused} times"
    );
}

#[test]
fn hostile_target_scenarios() {
    let target = marsnet_scenario::embedded_for("target")
        .expect("default")
        .name;
    scenario_property(target, &["target", "sweep"], 96);
    scenario_property(target, &["target", "design"], 24);
    scenario_property(target, &["target", "mc", "--trials", "8"], 16);
}

#[test]
fn hostile_tcm_scenarios() {
    scenario_property("phoenix-open", &["tcm", "design"], 16);
    scenario_property("phoenix-close", &["tcm", "mc", "--samples", "20"], 10);
}

#[test]
fn hostile_link_scenarios() {
    let link = marsnet_scenario::embedded_for("link")
        .expect("default")
        .name;
    scenario_property(link, &["link", "design"], 24);
    scenario_property(link, &["link", "mc", "--cases", "2"], 12);
}

/// `--set` strings: any key of the scenario (or none), any value text; parsing and loading
/// never panic, and every refusal is an error value.
#[test]
fn hostile_set_strings_never_panic() {
    let e = marsnet_scenario::embedded_for("target").expect("default");
    let source = marsnet_scenario::Source::embedded(e.name, "target").expect("source");
    let root = toml::Value::Table(toml::from_str(e.text).expect("parses"));
    let mut keys = Vec::new();
    leaves(&root, &mut Vec::new(), &mut keys);
    let keys: Vec<String> = keys
        .iter()
        .map(|p| {
            p.iter()
                .map(|s| match s {
                    Step::Key(k) => k.clone(),
                    Step::Index(i) => i.to_string(),
                })
                .collect::<Vec<_>>()
                .join(".")
        })
        .collect();
    let value = prop_oneof![
        hostile_value().prop_map(|v| v.to_string()),
        "\\PC{0,24}",
        "[0-9eE.+-]{1,30}",
    ];
    let key = prop_oneof![proptest::sample::select(keys), "[a-z_.\\[\\]0-9]{0,20}",];
    runner(512)
        .run(&(key, value), |(k, v)| {
            let arg = format!("{k}={v}");
            let loaded = std::panic::catch_unwind(|| match marsnet_scenario::Override::new(&arg) {
                Ok(o) => marsnet_scenario::load::<marsnet_probes::TargetScenario>(&source, &[o])
                    .map(|_| ())
                    .map_err(|e| e.to_string()),
                Err(e) => Err(e.to_string()),
            });
            prop_assert!(loaded.is_ok(), "--set {arg:?} panicked");
            Ok(())
        })
        .expect("property holds");
}

/// A mutation of a CSV table's text: a byte replaced, a line dropped or doubled, a number
/// replaced by a hostile one.
fn csv_mutation(text: &str) -> impl Strategy<Value = String> {
    let text = text.to_string();
    let lines = text.lines().count().max(1);
    (0..lines, 0..4_u8, hostile_value(), any::<u8>()).prop_map(move |(k, kind, v, byte)| {
        let mut rows: Vec<String> = text.lines().map(str::to_string).collect();
        match kind {
            0 => {
                rows.remove(k);
            }
            1 => rows.insert(k, rows[k].clone()),
            2 => {
                let fields: Vec<String> = rows[k]
                    .split(',')
                    .enumerate()
                    .map(|(i, f)| if i == 1 { v.to_string() } else { f.to_string() })
                    .collect();
                rows[k] = fields.join(",");
            }
            _ => {
                let mut b = rows[k].clone().into_bytes();
                if !b.is_empty() {
                    let at = usize::from(byte) % b.len();
                    b[at] = byte;
                }
                rows[k] = String::from_utf8_lossy(&b).into_owned();
            }
        }
        rows.join("\n")
    })
}

#[test]
fn hostile_csv_tables_never_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let pattern = std::fs::read_to_string(root.join("configs/antennas/lander_helix_standin.csv"))
        .expect("pattern");
    runner(256)
        .run(&csv_mutation(&pattern), |text| {
            let r = std::panic::catch_unwind(|| {
                let _ = marsnet_linkbudget::pattern::GainPattern::from_csv(&text, "mutated.csv");
            });
            prop_assert!(r.is_ok(), "pattern CSV panicked:\n{text}");
            Ok(())
        })
        .expect("property holds");
    let mut atmosphere = String::from("altitude_m,density_kg_m3\n");
    for k in 0..=20 {
        let h = f64::from(k) * 10_000.0;
        atmosphere.push_str(&format!("{h},{}\n", 0.0158 * (-h / 11_100.0).exp()));
    }
    runner(256)
        .run(&csv_mutation(&atmosphere), |text| {
            let r = std::panic::catch_unwind(|| {
                let _ = marsnet_atmosphere::DensityTable::from_text(
                    &text,
                    "mutated.csv",
                    marsnet_atmosphere::TableFormat::Csv,
                    marsnet_atmosphere::RangePolicy::default(),
                );
            });
            prop_assert!(r.is_ok(), "atmosphere CSV panicked:\n{text}");
            Ok(())
        })
        .expect("property holds");
}

/// Shard folders with one file damaged (a byte changed, the file cut or removed): merge
/// refuses (exit 2) or, for a change that means nothing (JSON spacing), merges; never panics,
/// never leaves a half-written folder.
#[test]
fn hostile_shard_folders_are_refused() {
    let made = tempfile::tempdir().expect("tempdir");
    let names = common::shards(&["-q", "target", "mc", "--trials", "6"], 2, made.path());
    let files = [
        "shard.json",
        "records.msgpack",
        "config.toml",
        "summary.json",
    ];
    let damage = (
        0..names.len(),
        0..files.len(),
        0..3_u8,
        any::<u16>(),
        any::<u8>(),
    );
    runner(16)
        .run(&damage, |(s, f, kind, at, byte)| {
            let tmp = tempfile::tempdir().expect("tempdir");
            for n in &names {
                std::fs::create_dir(tmp.path().join(n)).expect("mkdir");
                for e in std::fs::read_dir(made.path().join(n)).expect("read") {
                    let e = e.expect("entry");
                    if e.file_type().expect("type").is_file() {
                        std::fs::copy(e.path(), tmp.path().join(n).join(e.file_name()))
                            .expect("copy");
                    }
                }
            }
            let file = tmp.path().join(&names[s]).join(files[f]);
            let mut bytes = std::fs::read(&file).expect("read");
            let at = usize::from(at) % bytes.len().max(1);
            match kind {
                0 => bytes[at] ^= byte.max(1),
                1 => bytes.truncate(at),
                _ => bytes.clear(),
            }
            std::fs::write(&file, &bytes).expect("write");
            let mut args = vec!["-q", "merge"];
            args.extend(names.iter().map(String::as_str));
            args.extend(["--out", "out"]);
            let o = run(&args, tmp.path());
            let what = format!("{} of {} damaged ({kind})", files[f], names[s]);
            prop_assert!(
                matches!(o.code, Some(0 | 2)),
                "{what}: exit {:?}: {}",
                o.code,
                o.stderr
            );
            let inputs: Vec<&str> = names.iter().map(String::as_str).collect();
            check_run(&o, tmp.path(), &inputs, &what)
        })
        .expect("property holds");
}

//! A fourth analysis in one file: a 1-D ballistic drop with a dispersed drag coefficient. It
//! gets its shards, merge, summary.json, CSV and run.mcap from the engine alone.
//!
//! Model (constant density ρ): m dv/dt = m g − ½ ρ C_d A v², v(0) = 0, so with the terminal
//! speed v_t = √(2 m g / (ρ C_d A)) the fall from height h takes
//! t = (v_t / g) · acosh(exp(g h / v_t²)) (integrate v = v_t tanh(g t / v_t)).

use marsnet_engine::{
    Context, Done, Outputs, Run, RunRequest, ScenarioChoice, Study, StudyError, StudyInfo, Ui,
    Verify, merge, run,
};
use marsnet_output::CsvTable;
use marsnet_output::scene::log_message;
use marsnet_scenario::{Checks, Invalid, Rule, Validate};
use marsnet_stats::{Summary, TrialStream};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Drop {
    height_m: f64,
    mass_kg: f64,
    area_m2: f64,
    density_kg_m3: f64,
    cd: f64,
    cd_sigma: f64,
    trials: u64,
    seed: u64,
}

impl Default for Drop {
    fn default() -> Self {
        Self {
            height_m: 1000.0,
            mass_kg: 10.0,
            area_m2: 0.5,
            density_kg_m3: 0.02,
            cd: 1.2,
            cd_sigma: 0.05,
            trials: 60,
            seed: 7,
        }
    }
}

impl Validate for Drop {
    fn validate(&self) -> Vec<Invalid> {
        let mut v = Vec::new();
        let mut c = Checks::new(&mut v);
        for (k, x) in [
            ("height_m", self.height_m),
            ("mass_kg", self.mass_kg),
            ("area_m2", self.area_m2),
            ("density_kg_m3", self.density_kg_m3),
            ("cd", self.cd),
        ] {
            c.check(k, x, Rule::positive("> 0"));
        }
        v
    }
}

const G: f64 = 3.711;

fn fall_time_s(s: &Drop, cd: f64) -> f64 {
    let vt = (2.0 * s.mass_kg * G / (s.density_kg_m3 * cd * s.area_m2)).sqrt();
    vt / G * (G * s.height_m / (vt * vt)).exp().acosh()
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
struct Record {
    trial: u64,
    cd: f64,
    fall_s: f64,
}

#[derive(Debug, Serialize)]
struct Results {
    nominal_fall_s: f64,
    fall_s: Summary,
}

struct ToyDrop;

impl Study for ToyDrop {
    type Scenario = Drop;
    type Design = f64;
    type Record = Record;
    type Results = Results;

    const INFO: StudyInfo = StudyInfo::monte_carlo("toy", "mc", "trials", "seed");

    fn announce(&self, ctx: &Context<'_, Drop>) -> String {
        let (name, shard) = (ctx.scenario_name, ctx.shard);
        format!(
            "toy mc: {name}, {} drops, shard {shard}",
            ctx.scenario.trials
        )
    }
    fn design(&self, ctx: &Context<'_, Drop>) -> Result<f64, StudyError> {
        Ok(fall_time_s(ctx.scenario, ctx.scenario.cd))
    }
    fn trial(&self, run: Run<'_, Self>, seed: u64, i: u64) -> Result<Record, StudyError> {
        let s = run.scenario;
        let cd = TrialStream::new(seed, i).normal(s.cd, s.cd_sigma).max(0.1);
        Ok(Record {
            trial: i,
            cd,
            fall_s: fall_time_s(s, cd),
        })
    }
    fn results(&self, run: Run<'_, Self>, r: &[Record]) -> Result<Results, StudyError> {
        let v: Vec<f64> = r.iter().map(|r| r.fall_s).collect();
        Ok(Results {
            nominal_fall_s: *run.design,
            fall_s: Summary::from_values(&v).map_err(|e| StudyError::analysis("stats", e))?,
        })
    }
    fn report(&self, _: &Drop, r: &Results) -> String {
        format!(
            "fall time {:.3} ± {:.3} s\n",
            r.fall_s.mean, r.fall_s.std_dev
        )
    }
    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let mut t = CsvTable::new(["trial", "cd", "fall_s"]);
        for r in done.records {
            t.push(vec![(r.trial as i64).into(), r.cd.into(), r.fall_s.into()]);
            let msg = log_message(r.trial * 1_000_000_000, true, format!("{}", r.fall_s));
            out.mcap()
                .write("/toy/drop", r.trial * 1_000_000_000, &msg)?;
        }
        Ok(out.csv("drops.csv", &t)?)
    }
}

fn request(cfg: &std::path::Path, out: std::path::PathBuf, shard: Option<&str>) -> RunRequest {
    RunRequest {
        scenario: ScenarioChoice::File(cfg.to_path_buf()),
        out: Some(out),
        shard: shard.map(|s| s.parse().expect("shard")),
        ..Default::default()
    }
}

fn messages(path: &std::path::Path) -> Vec<(String, u64, Vec<u8>)> {
    let bytes = std::fs::read(path).expect("read mcap");
    mcap::MessageStream::new(&bytes)
        .expect("mcap")
        .map(|m| {
            let m = m.expect("message");
            (m.channel.topic.clone(), m.log_time, m.data.to_vec())
        })
        .collect()
}

#[test]
fn toy_drop_three_shards_merge_to_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tmp");
    let cfg = tmp.path().join("drop.toml");
    std::fs::write(&cfg, "height_m = 800.0\ntrials = 61\n").expect("write");
    let ui = Ui {
        quiet: true,
        verbose: false,
    };
    let whole = run(
        &ToyDrop,
        &request(&cfg, tmp.path().join("whole"), None),
        &ui,
    )
    .expect("run");
    let shards: Vec<_> = (1..=3)
        .map(|k| {
            let dir = tmp.path().join(format!("s{k}"));
            run(
                &ToyDrop,
                &request(&cfg, dir.clone(), Some(&format!("{k}/3"))),
                &ui,
            )
            .expect("shard");
            dir
        })
        .collect();
    let merged_dir = tmp.path().join("merged");
    let merged = merge(&ToyDrop, &shards, &merged_dir, false, Verify::All, &ui).expect("merge");
    assert_eq!(merged.report, whole.report);
    let results = |d: &std::path::Path| {
        let v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.join("summary.json")).expect("summary"))
                .expect("json");
        (
            v["results"].clone(),
            v["seed"].clone(),
            v["config_sha256"].clone(),
        )
    };
    assert_eq!(results(&whole.dir), results(&merged_dir));
    for f in ["drops.csv", "config.toml"] {
        assert_eq!(
            std::fs::read(whole.dir.join(f)).expect("whole"),
            std::fs::read(merged_dir.join(f)).expect("merged"),
            "{f} differs"
        );
    }
    assert_eq!(messages(&whole.dir.join("run.mcap")).len(), 61);
    assert_eq!(
        messages(&whole.dir.join("run.mcap")),
        messages(&merged_dir.join("run.mcap"))
    );
    // The analytic nominal: a drop without drag would take sqrt(2h/g); drag makes it longer.
    let nominal = results(&whole.dir).0["nominal_fall_s"]
        .as_f64()
        .expect("nominal");
    let vacuum = (2.0 * 800.0 / G).sqrt();
    println!("nominal fall {nominal:.4} s, vacuum {vacuum:.4} s");
    assert!(nominal > vacuum);

    // Verified, not trusted: a changed record file, a missing shard, a wrong study.
    let bytes = std::fs::read(shards[1].join("records.msgpack")).expect("records");
    let mut edited = bytes.clone();
    let last = edited.len() - 1;
    edited[last] ^= 1;
    std::fs::write(shards[1].join("records.msgpack"), &edited).expect("edit");
    let e = merge(
        &ToyDrop,
        &shards,
        &tmp.path().join("m2"),
        false,
        Verify::All,
        &ui,
    )
    .expect_err("edited");
    assert!(e.is_input() && e.to_string().contains("hash"), "{e}");
    std::fs::write(shards[1].join("records.msgpack"), &bytes).expect("restore");
    let e = merge(
        &ToyDrop,
        &shards[..2],
        &tmp.path().join("m3"),
        false,
        Verify::All,
        &ui,
    )
    .expect_err("missing");
    assert!(e.to_string().contains("shard 3/3 is missing"), "{e}");
    let e =
        merge(&ToyDrop, &shards, &shards[0], true, Verify::All, &ui).expect_err("into an input");
    assert!(e.is_input(), "{e}");
}

#[test]
fn toy_drop_cancelled_run_is_interrupted_and_writes_nothing() {
    let tmp = tempfile::tempdir().expect("tmp");
    let cfg = tmp.path().join("drop.toml");
    std::fs::write(&cfg, "trials = 100\n").expect("write");
    let out = tmp.path().join("run");
    let req = RunRequest {
        cancel: Some(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(
            true,
        ))),
        ..request(&cfg, out.clone(), None)
    };
    let e = run(&ToyDrop, &req, &Ui::default()).expect_err("cancelled");
    assert!(e.is_interrupted() && !e.is_input(), "{e:?}");
    assert!(!out.exists(), "no output folder");
    let names: Vec<_> = std::fs::read_dir(tmp.path())
        .expect("ls")
        .flatten()
        .collect();
    assert_eq!(names.len(), 1, "only the scenario file: {names:?}");
}

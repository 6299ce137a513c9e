//! `marsnet merge DIR... --out DIR`: combine the shard outputs of one Monte Carlo run.
//!
//! Checks that every directory is a shard of the same run (command, marsnet version, resolved
//! scenario hash, seed, shard count) and that the shards are exactly 1..N, then concatenates
//! the per-trial records in trial order and recomputes the statistics — so the merged
//! `results` equal those of the unsharded run exactly.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, anyhow, bail};
use marsnet_output::{OutputDir, RunInfo, sha256_hex};
use marsnet_probes::mc::record::from_csv;
use marsnet_probes::mc::results::NominalSite;

use crate::exit::Failure;
use crate::ui::Ui;

struct ShardDir {
    dir: PathBuf,
    summary: serde_json::Value,
    index: u64,
    count: u64,
}

fn read_json(p: &Path) -> anyhow::Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(p).with_context(|| format!("cannot read `{}`", p.display()))?;
    serde_json::from_str(&text).with_context(|| format!("`{}` is not valid JSON", p.display()))
}

fn load(dir: &Path) -> anyhow::Result<ShardDir> {
    let summary = read_json(&dir.join("summary.json"))?;
    let shard = &summary["results"]["shard"];
    let (Some(index), Some(count)) = (shard["index"].as_u64(), shard["count"].as_u64()) else {
        bail!(
            "`{}` is not a shard output (its summary.json has no results.shard)",
            dir.display()
        );
    };
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        summary,
        index,
        count,
    })
}

/// Merge shard directories into `out`: the first shard's manifest names the study.
pub fn run(dirs: &[PathBuf], out: &Path, force: bool, ui: &Ui) -> Result<(), Failure> {
    if let Some(first) = dirs.first()
        && first.join(marsnet_engine::MANIFEST_FILE).exists()
    {
        let m = marsnet_engine::read_manifest(first).map_err(crate::run::failure)?;
        return match m.command.as_str() {
            // ENGINE-MERGE-ARMS (each analysis adds its arm when it moves onto the engine)
            other => Err(Failure::Input(anyhow!(
                "merging `{other}` runs is not supported (only `target mc`, `tcm mc` and `link mc`)"
            ))),
        };
    }
    legacy_run(dirs, out, force, ui)
}

/// Shards written before the engine (results.shard in summary.json).
fn legacy_run(dirs: &[PathBuf], out: &Path, force: bool, ui: &Ui) -> Result<(), Failure> {
    let started = Instant::now();
    let shards: Vec<ShardDir> = dirs
        .iter()
        .map(|d| load(d))
        .collect::<anyhow::Result<_>>()
        .map_err(Failure::Input)?;
    check_compatible(&shards).map_err(Failure::Input)?;
    let first = &shards[0];
    let command = first.summary["command"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    match command.as_str() {
        "target mc" => merge_target(&shards, out, force, ui, started),
        "tcm mc" => merge_tcm(&shards, out, force, ui, started),
        "link mc" => merge_link(&shards, out, force, ui, started),
        _ => Err(Failure::Input(anyhow!(
            "merging `{command}` runs is not supported (only `target mc`, `tcm mc` and `link mc`)"
        ))),
    }
}

/// Read `file` of every shard, parse it, check every record's index belongs to its shard,
/// concatenate in index order and check the set is exactly 0..total.
fn gather<R>(
    shards: &[ShardDir],
    file: &str,
    parse: impl Fn(&str, &str) -> Result<Vec<R>, String>,
    index: impl Fn(&R) -> u64,
) -> Result<Vec<R>, Failure> {
    gather_with(
        shards,
        |s| {
            let p = s.dir.join(file);
            let text = std::fs::read_to_string(&p)
                .with_context(|| format!("cannot read `{}`", p.display()))
                .map_err(Failure::Input)?;
            parse(&text, &p.display().to_string()).map_err(|e| Failure::Input(anyhow!(e)))
        },
        index,
    )
}

/// [`gather`] with the shard's records read by `read`.
fn gather_with<R>(
    shards: &[ShardDir],
    read: impl Fn(&ShardDir) -> Result<Vec<R>, Failure>,
    index: impl Fn(&R) -> u64,
) -> Result<Vec<R>, Failure> {
    let mut records = Vec::new();
    for s in shards {
        let recs = read(s)?;
        if let Some(r) = recs.iter().find(|r| index(r) % s.count != s.index - 1) {
            return Err(Failure::Input(anyhow!(
                "`{}` holds record {} which does not belong to shard {}/{}",
                s.dir.display(),
                index(r),
                s.index,
                s.count
            )));
        }
        records.extend(recs);
    }
    records.sort_by_key(&index);
    let total = shards[0].summary["results"]["shard"]["total_trials"]
        .as_u64()
        .unwrap_or(0);
    let unique = records.windows(2).all(|w| index(&w[0]) != index(&w[1]));
    if !unique || records.len() as u64 != total {
        return Err(Failure::Input(anyhow!(
            "the shards hold {} records{}, the run has {total}",
            records.len(),
            if unique { "" } else { " with duplicates" }
        )));
    }
    Ok(records)
}

/// The shards' config.toml (identical for all: their hashes were compared).
fn shard_config(shards: &[ShardDir]) -> Result<Vec<u8>, Failure> {
    Ok(std::fs::read(shards[0].dir.join("config.toml"))
        .context("reading the shard's config.toml")?)
}

/// run.mcap of a merged run, with the shards' metadata and config attachment.
fn merged_log(
    out_dir: &OutputDir,
    command: &str,
    seed: Option<u64>,
    config: &[u8],
) -> Result<marsnet_output::McapLog, Failure> {
    let meta = marsnet_output::RunMetadata {
        version: env!("CARGO_PKG_VERSION").to_string(),
        command: command.into(),
        seed,
        argv: std::env::args().collect(),
        config_sha256: sha256_hex(config),
    };
    Ok(
        marsnet_output::McapLog::create(&out_dir.path().join("run.mcap"), &meta, config)
            .map_err(anyhow::Error::from)?,
    )
}

/// Write config.toml and summary.json, then move the directory into place.
fn finish(
    out_dir: OutputDir,
    shards: &[ShardDir],
    config: &[u8],
    results: &impl serde::Serialize,
    started: Instant,
    ui: &Ui,
) -> Result<(), Failure> {
    let first = &shards[0];
    out_dir
        .write_bytes("config.toml", config)
        .map_err(anyhow::Error::from)?;
    let info = RunInfo {
        marsnet_version: env!("CARGO_PKG_VERSION").to_string(),
        command: first.summary["command"]
            .as_str()
            .unwrap_or_default()
            .to_string(),
        scenario: first.summary["scenario"]
            .as_str()
            .unwrap_or_default()
            .to_string(),
        config_sha256: sha256_hex(config),
        seed: first.summary["seed"].as_u64(),
        threads: rayon::current_num_threads(),
        wall_s: started.elapsed().as_secs_f64(),
    };
    out_dir
        .write_json(
            "summary.json",
            &info.summary(results).map_err(anyhow::Error::from)?,
        )
        .map_err(anyhow::Error::from)?;
    let dir = out_dir.commit().map_err(anyhow::Error::from)?;
    ui.note(format!(
        "merged {} shards into {}",
        shards.len(),
        dir.display()
    ));
    Ok(())
}

fn merge_tcm(
    shards: &[ShardDir],
    out: &Path,
    force: bool,
    ui: &Ui,
    started: Instant,
) -> Result<(), Failure> {
    let first = &shards[0];
    let ctx: marsnet_tcm::mc::results::McContext =
        serde_json::from_value(first.summary["results"]["context"].clone()).map_err(|e| {
            Failure::Input(anyhow!(
                "`{}`: summary.json lacks a readable results.context ({e})",
                first.dir.display()
            ))
        })?;
    let records = gather(
        shards,
        "samples.csv",
        |text, src| marsnet_tcm::mc::record::from_csv(&ctx.names, text, src),
        |r| r.sample,
    )?;
    let results = marsnet_tcm::mc::results::results(&ctx, &records)
        .map_err(|e| Failure::Analysis(e.into()))?;
    let out_dir = OutputDir::create(out, force).map_err(|e| Failure::Input(e.into()))?;
    let config = shard_config(shards)?;
    let seed = first.summary["seed"].as_u64();
    let log = merged_log(&out_dir, "tcm mc", seed, &config)?;
    let text = crate::tcm::mc_text(&results, seed.unwrap_or(0));
    crate::tcm::write_mc_outputs(&out_dir, log, &results, &records, &text)?;
    print!("{text}");
    finish(out_dir, shards, &config, &results, started, ui)
}

/// `link mc`: the nominal design is recomputed from the shards' (identical) config.toml; the
/// cases come from each shard's cases.csv and case_traces.f32.
fn merge_link(
    shards: &[ShardDir],
    out: &Path,
    force: bool,
    ui: &Ui,
    started: Instant,
) -> Result<(), Failure> {
    use marsnet_link::scenario::LinkScenario;
    let config = shard_config(shards)?;
    let source = marsnet_scenario::Source::from_path(&shards[0].dir.join("config.toml"))
        .map_err(|e| Failure::Input(e.into()))?;
    let sc: LinkScenario = marsnet_scenario::load::<LinkScenario>(&source, &[])
        .map_err(|e| Failure::Input(e.into()))?
        .scenario;
    let (eph, entry) =
        marsnet_link::design::ephemeris(&sc).map_err(|e| Failure::Input(e.into()))?;
    let d = marsnet_link::design::run_with(&sc, &eph, entry)
        .map_err(|e| Failure::Analysis(e.into()))?;
    let names: Vec<String> = d.assets.iter().map(|a| a.asset.name.clone()).collect();
    let records = gather_with(
        shards,
        |s| {
            let read = |f: &str| {
                let p = s.dir.join(f);
                std::fs::read(&p)
                    .with_context(|| format!("cannot read `{}`", p.display()))
                    .map_err(Failure::Input)
            };
            let csv_text = String::from_utf8_lossy(&read("cases.csv")?).into_owned();
            marsnet_link::mc::record::read(
                &csv_text,
                &read("case_traces.f32")?,
                &names,
                sc.orbiters.len(),
                sc.flybys.len(),
                &s.dir.display().to_string(),
            )
            .map_err(|e| Failure::Input(anyhow!(e)))
        },
        |r| r.case,
    )?;
    let results = marsnet_link::mc::results_of(&sc, &d, &records);
    let value = crate::link::mc_summary(&sc, &results)?;
    let out_dir = OutputDir::create(out, force).map_err(|e| Failure::Input(e.into()))?;
    let seed = shards[0].summary["seed"].as_u64();
    let log = merged_log(&out_dir, "link mc", seed, &config)?;
    let report = crate::link::mc_text(&results);
    crate::link::write_mc_outputs(&out_dir, log, &sc, &d, &results, &records, &report)?;
    print!("{report}");
    finish(out_dir, shards, &config, &value, started, ui)
}

fn merge_target(
    shards: &[ShardDir],
    out: &Path,
    force: bool,
    ui: &Ui,
    started: Instant,
) -> Result<(), Failure> {
    let first = &shards[0];
    let probes: std::cell::RefCell<Option<Vec<String>>> = std::cell::RefCell::new(None);
    let records = gather(
        shards,
        "trials.csv",
        |text, src| {
            let (pr, recs) = from_csv(text, src)?;
            let mut known = probes.borrow_mut();
            if let Some(existing) = known.as_ref()
                && existing != &pr
            {
                return Err(format!(
                    "`{src}` has different probes ({pr:?} vs {existing:?})"
                ));
            }
            *known = Some(pr);
            Ok(recs)
        },
        |r| r.trial,
    )?;
    let probes = probes.into_inner().unwrap_or_default();
    let nominal: Vec<NominalSite> = first.summary["results"]["nominal_network"]
        .as_array()
        .ok_or_else(|| {
            Failure::Input(anyhow!(
                "`{}`: summary.json lacks results.nominal_network",
                first.dir.display()
            ))
        })?
        .iter()
        .map(|v| NominalSite {
            probe: v["probe"].as_str().unwrap_or_default().to_string(),
            lat_deg: v["lat_deg"].as_f64().unwrap_or(f64::NAN),
            lon_deg: v["lon_deg"].as_f64().unwrap_or(f64::NAN),
        })
        .collect();
    let results =
        crate::target::mc_results_json(&nominal, &records, &first.summary["results"]["network"])?;
    let out_dir = OutputDir::create(out, force).map_err(|e| Failure::Input(e.into()))?;
    crate::target::write_mc_files(&out_dir, &probes, &nominal, &records)
        .map_err(anyhow::Error::from)?;
    let seed = first.summary["seed"].as_u64();
    print!("{}", crate::target::mc_text(&results, seed.unwrap_or(0)));
    finish(
        out_dir,
        shards,
        &shard_config(shards)?,
        &results,
        started,
        ui,
    )
}

fn check_compatible(shards: &[ShardDir]) -> anyhow::Result<()> {
    let first = &shards[0];
    for s in &shards[1..] {
        for (key, what) in [
            ("command", "commands"),
            ("marsnet_version", "marsnet versions"),
            ("config_sha256", "scenarios (config.toml hashes)"),
            ("seed", "seeds"),
        ] {
            if s.summary[key] != first.summary[key] {
                bail!(
                    "`{}` and `{}` are shards of different runs: different {what} ({} vs {})",
                    first.dir.display(),
                    s.dir.display(),
                    first.summary[key],
                    s.summary[key]
                );
            }
        }
        if s.count != first.count {
            bail!(
                "`{}` is shard {}/{} but `{}` is {}/{}",
                s.dir.display(),
                s.index,
                s.count,
                first.dir.display(),
                first.index,
                first.count
            );
        }
    }
    let mut seen = vec![false; first.count as usize];
    for s in shards {
        let k = (s.index - 1) as usize;
        if k >= seen.len() || seen[k] {
            bail!(
                "shard {}/{} given twice (`{}`)",
                s.index,
                s.count,
                s.dir.display()
            );
        }
        seen[k] = true;
    }
    if let Some(missing) = seen.iter().position(|x| !x) {
        bail!("shard {}/{} is missing", missing + 1, first.count);
    }
    Ok(())
}

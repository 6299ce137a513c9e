//! Truth: the MCAP file read back with the `mcap` crate's reader (chunk CRCs validated) and
//! every message decoded with the schema stored in the file, compared with summary.json and
//! trials.csv written by the same run.

mod common;

use std::collections::HashMap;
use std::path::Path;

use foxglove::messages::{LocationFix, Log, SceneUpdate};
use mcap::read::{attachment, metadata};
use prost::Message as _;
use prost_types::FileDescriptorSet;

/// Run the binary, asserting success.
fn marsnet(args: &[&str], cwd: &Path) {
    common::marsnet_ok(args, cwd);
}

/// An entry of the summary section's index of named records (metadata, attachments).
trait IndexEntry {
    /// The name of the record it points to.
    fn record_name(&self) -> &str;
}

impl IndexEntry for mcap::records::MetadataIndex {
    fn record_name(&self) -> &str {
        &self.name
    }
}

impl IndexEntry for mcap::records::AttachmentIndex {
    fn record_name(&self) -> &str {
        &self.name
    }
}

/// The record called `name` in one of the summary section's indexes (`metadata_indexes`,
/// `attachment_indexes`), read from the file's `bytes` with `read`.
fn indexed<'b, I: IndexEntry, R>(
    bytes: &'b [u8],
    index: &[I],
    name: &str,
    read: impl Fn(&'b [u8], &I) -> mcap::McapResult<R>,
) -> R {
    let entry = index
        .iter()
        .find(|i| i.record_name() == name)
        .unwrap_or_else(|| panic!("no record {name} in the summary's index"));
    read(bytes, entry).unwrap_or_else(|e| panic!("reading {name}: {e}"))
}

/// Decode a flat protobuf message (scalars and strings only) by the field names of its schema:
/// an independent, schema-driven decoder for marsnet's own records.
fn decode_flat(schema_name: &str, schema: &[u8], data: &[u8]) -> HashMap<String, String> {
    let fds = FileDescriptorSet::decode(schema).expect("schema is a FileDescriptorSet");
    let short = schema_name.rsplit('.').next().expect("name");
    let msg = fds
        .file
        .iter()
        .flat_map(|f| f.message_type.iter())
        .find(|m| m.name() == short)
        .unwrap_or_else(|| panic!("schema {schema_name} not in its descriptor set"));
    let names: HashMap<i32, (String, i32)> = msg
        .field
        .iter()
        .map(|f| (f.number(), (f.name().to_string(), f.r#type.unwrap_or(0))))
        .collect();
    let mut out = HashMap::new();
    let mut i = 0;
    let varint = |i: &mut usize| {
        let (mut v, mut shift) = (0u64, 0);
        loop {
            let b = data[*i];
            *i += 1;
            v |= u64::from(b & 0x7f) << shift;
            shift += 7;
            if b < 0x80 {
                return v;
            }
        }
    };
    while i < data.len() {
        let key = varint(&mut i);
        let (field, wire) = ((key >> 3) as i32, key & 7);
        let (name, ty) = names
            .get(&field)
            .cloned()
            .unwrap_or_else(|| (format!("#{field}"), 0));
        let value = match wire {
            0 => varint(&mut i).to_string(),
            1 => {
                let b: [u8; 8] = data[i..i + 8].try_into().expect("8 bytes");
                i += 8;
                if ty == prost_types::field_descriptor_proto::Type::Double as i32 {
                    format!("{}", f64::from_le_bytes(b))
                } else {
                    u64::from_le_bytes(b).to_string()
                }
            }
            2 => {
                let n = varint(&mut i) as usize;
                let s = String::from_utf8_lossy(&data[i..i + n]).into_owned();
                i += n;
                s
            }
            other => panic!("unexpected wire type {other} in {schema_name}"),
        };
        out.insert(name, value);
    }
    out
}

/// One row of `trials.csv`, read independently of the library (header names, not positions).
struct TrialRow {
    trial: u64,
    ok: bool,
    center_error_km: f64,
    shape_error_km: f64,
    max_separation_km: f64,
    sites_deg: Vec<[f64; 2]>,
}

/// The probes (from the `lat_<probe>_deg` columns) and rows of `trials.csv`.
fn read_trials_csv(text: &str) -> (Vec<String>, Vec<TrialRow>) {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("trials.csv lacks {name}"))
    };
    let probes: Vec<String> = header
        .iter()
        .filter_map(|c| c.strip_prefix("lat_").and_then(|c| c.strip_suffix("_deg")))
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|line| {
            // The message (quoted, last) may hold commas: split off the other columns only.
            let f: Vec<&str> = line.splitn(header.len(), ',').collect();
            let num = |name: &str| -> f64 {
                let v = f[col(name)];
                if v.is_empty() {
                    f64::NAN
                } else {
                    v.parse().expect("number")
                }
            };
            let ok = f[col("status")] == "ok";
            TrialRow {
                trial: f[col("trial")].parse().expect("trial"),
                ok,
                center_error_km: num("center_error_km"),
                shape_error_km: num("shape_error_km"),
                max_separation_km: num("max_separation_km"),
                sites_deg: if ok {
                    probes
                        .iter()
                        .map(|p| [num(&format!("lat_{p}_deg")), num(&format!("lon_{p}_deg"))])
                        .collect()
                } else {
                    Vec::new()
                },
            }
        })
        .collect();
    (probes, rows)
}

#[test]
fn mcap_target_mc_reads_back_with_crcs_and_matches_summary_and_csv() {
    // Two runs with the same command line (argv is recorded in the file) in two directories.
    let tmp = tempfile::tempdir().expect("tempdir");
    let tmp2 = tempfile::tempdir().expect("tempdir");
    marsnet(
        &["-q", "target", "mc", "--trials", "50", "--out", "a"],
        tmp.path(),
    );
    marsnet(
        &["-q", "target", "mc", "--trials", "50", "--out", "a"],
        tmp2.path(),
    );
    let bytes = std::fs::read(tmp.path().join("a/run.mcap")).expect("mcap");
    let again = std::fs::read(tmp2.path().join("a/run.mcap")).expect("mcap");
    assert!(
        bytes == again,
        "two runs with the same seed must write identical MCAP bytes"
    );
    let summary = common::summary(&tmp.path().join("a"));
    let csv = std::fs::read_to_string(tmp.path().join("a/trials.csv")).expect("csv");
    let (probes, records) = read_trials_csv(&csv);
    let ok = records.iter().filter(|r| r.ok).count();

    let s = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("has a summary section");
    // Metadata and attachment.
    let md = indexed(&bytes, &s.metadata_indexes, "marsnet.run", metadata);
    assert_eq!(md.metadata["command"], "target mc");
    assert_eq!(md.metadata["seed"], summary["seed"].to_string());
    assert_eq!(
        md.metadata["config_sha256"],
        summary["config_sha256"].as_str().expect("hash")
    );
    let att = indexed(&bytes, &s.attachment_indexes, "config.toml", attachment);
    assert_eq!(
        &att.data[..],
        &std::fs::read(tmp.path().join("a/config.toml")).expect("config")[..]
    );

    let mut counts: HashMap<String, u64> = HashMap::new();
    let mut last = 0u64;
    let mut trial_msgs = Vec::new();
    let mut fixes = Vec::new();
    let stream = mcap::MessageStream::new_with_options(
        &bytes,
        mcap::read::Options::ValidateChunkCrcs.into(),
    )
    .expect("stream");
    for m in stream {
        let m = m.expect("message reads with valid CRCs");
        assert!(m.log_time >= last, "log_time must not decrease");
        assert_eq!(m.log_time, m.publish_time);
        last = m.log_time;
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(schema.encoding, "protobuf");
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        match schema.name.as_str() {
            "foxglove.LocationFix" => fixes.push((
                m.log_time,
                LocationFix::decode(&m.data[..]).expect("LocationFix"),
            )),
            "foxglove.SceneUpdate" => {
                let su = SceneUpdate::decode(&m.data[..]).expect("SceneUpdate");
                assert!(
                    su.entities
                        .iter()
                        .any(|e| e.id == "mars" && e.frame_id == "mars_fixed")
                );
                assert_eq!(
                    su.entities
                        .iter()
                        .filter(|e| e.id.starts_with("trajectory/"))
                        .count(),
                    probes.len()
                );
            }
            "foxglove.Log" => {
                Log::decode(&m.data[..]).expect("Log");
            }
            other => trial_msgs.push((m.log_time, decode_flat(other, &schema.data, &m.data))),
        }
    }
    let stats = s.stats.expect("statistics");
    assert_eq!(stats.message_count, counts.values().sum::<u64>());
    assert_eq!(
        counts["/target/trial"],
        records.len() as u64,
        "one trial record per trial"
    );
    assert_eq!(
        counts["/target/landing_site"],
        (ok * probes.len()) as u64,
        "one fix per probe per landed trial"
    );
    assert_eq!(counts["/target/scene"], 1);
    println!(
        "run.mcap: {counts:?}, {} bytes, identical across runs",
        bytes.len()
    );
    for ((t, m), r) in trial_msgs.iter().zip(&records) {
        assert_eq!(m["trial"], r.trial.to_string());
        assert_eq!(*t, r.trial * 1_000_000_000, "trial index x 1 s");
        for (k, v) in [
            ("center_error_km", r.center_error_km),
            ("shape_error_km", r.shape_error_km),
            ("max_separation_km", r.max_separation_km),
        ] {
            assert_eq!(m[k], format!("{v}"), "trial {} {k}", r.trial);
        }
    }
    let mut k = 0;
    for r in records.iter().filter(|r| r.ok) {
        for (p, site) in probes.iter().zip(&r.sites_deg) {
            let (t, f) = &fixes[k];
            k += 1;
            assert_eq!(*t, r.trial * 1_000_000_000);
            assert_eq!(
                (f.latitude, f.longitude),
                (site[0], site[1]),
                "trial {} probe {p}",
                r.trial
            );
            assert!(
                f.metadata
                    .iter()
                    .any(|kv| kv.key == "probe" && &kv.value == p)
            );
        }
    }
    // The summary's worst shape error is one of the decoded records.
    let worst = summary["results"]["shape_error_km"]["max"]
        .as_f64()
        .expect("max");
    assert!(
        trial_msgs
            .iter()
            .any(|(_, m)| m["shape_error_km"] == format!("{worst}"))
    );
}

#[test]
fn mcap_sweep_and_design_read_back() {
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet(&["-q", "target", "sweep", "--out", "s"], tmp.path());
    marsnet(&["-q", "target", "design", "--out", "d"], tmp.path());
    for (dir, fixes) in [("s", 48u64), ("d", 6)] {
        let bytes = std::fs::read(tmp.path().join(dir).join("run.mcap")).expect("mcap");
        let mut n = 0;
        for m in mcap::MessageStream::new_with_options(
            &bytes,
            mcap::read::Options::ValidateChunkCrcs.into(),
        )
        .expect("stream")
        {
            let m = m.expect("valid");
            if m.channel.topic == "/target/landing_site" {
                LocationFix::decode(&m.data[..]).expect("decodes");
                n += 1;
            }
        }
        assert_eq!(n, fixes, "{dir}: landing sites");
    }
}

#[test]
fn foxglove_layout_parses_and_uses_only_topics_the_mc_file_has() {
    let layout: serde_json::Value =
        serde_json::from_str(include_str!("../configs/foxglove/target-mc.json"))
            .expect("layout is JSON");
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet(
        &["-q", "target", "mc", "--trials", "3", "--out", "m"],
        tmp.path(),
    );
    let bytes = std::fs::read(tmp.path().join("m/run.mcap")).expect("mcap");
    let s = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("summary");
    let topics: Vec<String> = s.channels.values().map(|c| c.topic.clone()).collect();
    let text = layout.to_string();
    let mut used = Vec::new();
    for part in text.split('"').filter(|p| p.starts_with('/')) {
        let topic = part.split('.').next().unwrap_or(part).to_string();
        assert!(
            topics.contains(&topic),
            "layout uses {topic}, the file has {topics:?}"
        );
        used.push(topic);
    }
    assert!(used.iter().any(|t| t == "/target/scene") && used.iter().any(|t| t == "/target/trial"));
    let panels = layout["configById"].as_object().expect("panels");
    assert!(
        panels.keys().any(|k| k.starts_with("3D!"))
            && panels.keys().any(|k| k.starts_with("Plot!"))
    );
    assert!(panels.keys().any(|k| k.starts_with("RawMessages!")));
}

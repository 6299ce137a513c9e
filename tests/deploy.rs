//! The cluster recipes of `deploy/` (issue 18): the README quotes each file exactly, and the
//! Slurm scripts run end to end — with `tests/deploy/sbatch`, a stand-in that executes the array
//! tasks and the merge job in order — into a merged run equal to the unsharded run.

mod common;

use std::path::Path;
use std::process::Command;

const FILES: [&str; 4] = [
    "deploy/slurm/submit.sh",
    "deploy/slurm/mc-array.sbatch",
    "deploy/slurm/merge.sbatch",
    "deploy/k8s/mc-indexed-job.yaml",
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The fenced block after `<!-- deploy: FILE -->` in the README.
fn quoted<'a>(readme: &'a str, file: &str) -> Option<&'a str> {
    let after = readme.split_once(&format!("<!-- deploy: {file} -->"))?.1;
    let body = after.split_once("```")?.1.split_once('\n')?.1;
    Some(body.split_once("```")?.0)
}

#[test]
fn readme_quotes_every_deploy_file_exactly() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README");
    for f in FILES {
        let file = std::fs::read_to_string(root().join(f)).expect(f);
        let quote = quoted(&readme, f).unwrap_or_else(|| panic!("README does not quote {f}"));
        assert_eq!(quote, file, "README's quote of {f} differs from the file");
    }
}

#[test]
fn slurm_scripts_run_the_shards_and_the_merge_into_the_unsharded_result() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let stand_in = root().join("tests/deploy");
    let path = format!(
        "{}:{}",
        stand_in.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new("bash")
        .arg(root().join("deploy/slurm/submit.sh"))
        .args(["runs", "3", "target", "mc", "--trials", "9", "--seed", "5"])
        .env("PATH", path)
        .env("MARSNET_BIN", env!("CARGO_BIN_EXE_marsnet"))
        .current_dir(tmp.path())
        .output()
        .expect("submit.sh");
    let said = common::text(&out.stdout);
    println!("{said}{}", common::text(&out.stderr));
    assert!(out.status.success(), "submit.sh failed");
    assert!(said.contains("(3 shards)"), "{said}");
    common::marsnet_ok(
        &[
            "-q", "target", "mc", "--trials", "9", "--seed", "5", "--out", "whole",
        ],
        tmp.path(),
    );
    common::assert_same_run(&tmp.path().join("whole"), &tmp.path().join("runs/merged"));
}

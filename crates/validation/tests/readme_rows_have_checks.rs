//! The other direction of the harness: every row of README.md's validation table names a test
//! function that exists (`fn <test>(` in a `.rs` file under `crates/*/tests`, `crates/*/src`
//! or `tests/`) and hands its checks to the harness, so no row outlives its test.

use std::path::Path;

use marsnet_validation::{readme_rows, row_id, workspace_root};

fn rust_files(dir: &Path, out: &mut Vec<String>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs")
            && let Ok(text) = std::fs::read_to_string(&p)
        {
            out.push(text);
        }
    }
}

#[test]
fn every_readme_row_is_made_by_a_check() {
    let root = workspace_root(Path::new(env!("CARGO_MANIFEST_DIR"))).expect("workspace root");
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let rows = readme_rows(&readme);
    assert!(!rows.is_empty(), "README.md has no harness table");
    let mut sources = Vec::new();
    rust_files(&root.join("tests"), &mut sources);
    if let Ok(rd) = std::fs::read_dir(root.join("crates")) {
        for e in rd.flatten() {
            if e.file_name() != "validation" {
                rust_files(&e.path().join("tests"), &mut sources);
                rust_files(&e.path().join("src"), &mut sources);
            }
        }
    }
    let orphans: Vec<&String> = rows
        .iter()
        .filter(|r| {
            let test = row_id(r).unwrap_or_default();
            !sources.iter().any(|s| {
                s.contains(&format!("fn {test}(")) && s.contains(&format!("test: \"{test}\""))
            })
        })
        .collect();
    println!(
        "{} README rows, {} without a check",
        rows.len(),
        orphans.len()
    );
    assert!(
        orphans.is_empty(),
        "README rows whose test does not exist or does not use the harness: {orphans:#?}"
    );
}

//! Every text reader of the crate against the rejection table `tests/data/reader-errors.txt`:
//! each input must be rejected, and the error with its causes (as the binary prints them) must
//! name the origin, the line and what is wrong. The table's header comment gives its syntax.
//! Also the file errors of [`DensityTable::from_path`] (missing, endless, bad content).

use std::error::Error;
use std::path::Path;

use marsnet_atmosphere::{DensityTable, KlModel, PerturbationEnsemble, RangePolicy, TableFormat};

const CASES: &str = include_str!("data/reader-errors.txt");
const DENSITY_FIXTURE: &str = include_str!("data/density-two-profiles.txt");
/// A 4-altitude Karhunen–Loève model as [`KlModel::to_csv_string`] writes it.
const KL_FIXTURE: &str = include_str!("data/kl-four-altitudes.csv");

/// The error's message followed by its causes', joined by `: `.
fn chain(e: &dyn Error) -> String {
    let mut msg = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        msg.push_str(": ");
        msg.push_str(&c.to_string());
        cause = c.source();
    }
    msg
}

/// Runs `reader` on `text`: the error chain, or `None` if the text was accepted.
fn rejection(reader: &str, text: &str) -> Option<String> {
    let policy = RangePolicy::default();
    let result = match reader {
        "csv" => DensityTable::from_text(text, "test.csv", TableFormat::Csv, policy).map(drop),
        "marsgram-output" => {
            let format = TableFormat::MarsgramOutput;
            DensityTable::from_text(text, "OUTPUT.txt", format, policy).map(drop)
        }
        "ensemble-csv" => PerturbationEnsemble::from_csv_str(text, "e.csv").map(drop),
        "density-txt" => {
            PerturbationEnsemble::from_marsgram_density_str(text, "Density.txt").map(drop)
        }
        "kl-csv" => KlModel::from_csv_str(text, "kl.csv").map(drop),
        other => panic!("unknown reader `{other}` in reader-errors.txt"),
    };
    result.err().map(|e| chain(&e))
}

/// The input text of a table cell (see the table's header comment).
fn input(cell: &str) -> String {
    let mut edits = cell.split(" ~ ");
    let mut text = match edits.next().unwrap_or_default() {
        "@density" => DENSITY_FIXTURE.to_owned(),
        "@kl" => KL_FIXTURE.to_owned(),
        literal => return literal.replace("\\n", "\n"),
    };
    for edit in edits {
        let edit = edit.replace("\\n", "\n");
        if let Some((line, replacement)) = edit.split_once(":=") {
            let line: usize = line
                .trim()
                .parse()
                .unwrap_or_else(|e| panic!("{edit}: {e}"));
            let mut lines: Vec<&str> = text.lines().collect();
            lines[line - 1] = replacement.strip_prefix(' ').unwrap_or(replacement);
            text = lines.join("\n");
        } else if let Some((from, to)) = edit.split_once("=>") {
            let from = from.strip_suffix(' ').unwrap_or(from);
            let to = to.strip_prefix(' ').unwrap_or(to);
            assert!(
                text.contains(from),
                "edit `{edit}`: `{from}` not in the text"
            );
            text = text.replacen(from, to, 1);
        } else {
            panic!("edit `{edit}` is neither `N := TEXT` nor `FROM => TO`");
        }
    }
    text
}

#[test]
fn every_reader_rejects_the_table_inputs_naming_origin_and_line() {
    let mut checked = 0;
    for (number, row) in CASES.lines().enumerate() {
        if row.trim().is_empty() || row.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = row.splitn(3, " | ").collect();
        let [reader, cell, parts] = cells[..] else {
            panic!("reader-errors.txt line {}: expected 3 cells", number + 1);
        };
        let text = input(cell);
        let Some(msg) = rejection(reader, &text) else {
            panic!(
                "reader-errors.txt line {}: {reader} accepted {text:?}",
                number + 1
            );
        };
        for part in parts.split("; ") {
            assert!(
                msg.contains(part),
                "reader-errors.txt line {}: expected `{part}` in: {msg}",
                number + 1
            );
        }
        checked += 1;
    }
    assert!(
        checked >= 45,
        "expected at least 45 cases, checked {checked}"
    );
}

#[test]
fn the_edited_bases_are_accepted_unedited() {
    for (reader, text) in [("density-txt", DENSITY_FIXTURE), ("kl-csv", KL_FIXTURE)] {
        assert_eq!(
            rejection(reader, text),
            None,
            "{reader}: the base must be valid"
        );
    }
}

#[test]
fn file_errors_name_the_path_and_keep_the_cause() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let bad = dir.path().join("bad.txt");
    std::fs::write(&bad, "HgtMOLA Denkgm3\n0 1e-2\n0.5 oops\n").unwrap_or_else(|e| panic!("{e}"));
    let missing = Path::new("/nonexistent-marsnet-dir/no-such-table.csv");
    // Over the 64 MiB cap (a sparse file: its size is refused before anything is read).
    let huge = dir.path().join("huge.csv");
    std::fs::File::create(&huge)
        .and_then(|f| f.set_len((64 << 20) + 1))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut cases = vec![
        (
            huge.as_path(),
            TableFormat::Csv,
            vec!["huge.csv", "more than 67108864 bytes"],
        ),
        (
            bad.as_path(),
            TableFormat::MarsgramOutput,
            vec!["bad.txt", "line 3", "`oops`"],
        ),
        (
            missing,
            TableFormat::Csv,
            vec!["table `/nonexistent-marsnet-dir/no-such-table.csv`"],
        ),
    ];
    if Path::new("/dev/zero").exists() {
        let endless = vec![
            "atmosphere table `/dev/zero`",
            "not a regular file (a device)",
        ];
        cases.push((Path::new("/dev/zero"), TableFormat::Csv, endless));
    }
    for (path, format, parts) in cases {
        match DensityTable::from_path(path, format, RangePolicy::default()) {
            Ok(t) => panic!("{}: expected an error, got {t:?}", path.display()),
            Err(e) => {
                assert!(e.source().is_some(), "{}: expected a cause", path.display());
                let msg = chain(&e);
                for part in parts {
                    assert!(msg.contains(part), "expected `{part}` in: {msg}");
                }
            }
        }
    }
}

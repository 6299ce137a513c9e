//! `marsnet completions SHELL` and `marsnet man [COMMAND...]`: non-empty, and naming every
//! subcommand a user can type.

mod common;

use common::{marsnet_fails, marsnet_ok, text};

/// Every command word, top level and nested.
const WORDS: [&str; 11] = [
    "trade",
    "target",
    "tcm",
    "link",
    "merge",
    "scenarios",
    "completions",
    "man",
    "sweep",
    "design",
    "mc",
];

#[test]
fn completions_for_every_shell_name_every_subcommand() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for shell in ["bash", "zsh", "fish", "powershell", "elvish"] {
        let out = text(&marsnet_ok(&["completions", shell], tmp.path()).stdout);
        assert!(out.len() > 1000, "{shell}: {} bytes", out.len());
        for w in WORDS
            .iter()
            .chain(&["show", "samples", "cases", "trials", "seed", "shard"])
        {
            assert!(out.contains(w), "{shell} completions lack `{w}`");
        }
    }
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("ls").count(),
        0,
        "wrote nothing"
    );
}

#[test]
fn man_page_names_every_command_and_each_command_has_its_own() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let top = text(&marsnet_ok(&["man"], tmp.path()).stdout);
    assert!(
        top.starts_with(".ie") || top.contains(".TH marsnet 1"),
        "roff: {top:.80}"
    );
    for w in WORDS {
        assert!(top.contains(w), "marsnet(1) lacks `{w}`");
    }
    for (words, title, flag) in [
        (&["target", "mc"][..], ".TH marsnet-target-mc 1", "trials"),
        (&["tcm", "mc"][..], ".TH marsnet-tcm-mc 1", "samples"),
        (&["link", "mc"][..], ".TH marsnet-link-mc 1", "cases"),
        (&["link"][..], ".TH marsnet-link 1", "design"),
    ] {
        let page = text(&marsnet_ok(&[&["man"][..], words].concat(), tmp.path()).stdout);
        assert!(page.contains(title), "{words:?}: {page:.200}");
        assert!(page.contains(flag), "{words:?} lacks {flag}");
    }
    marsnet_fails(
        &["man", "tcm", "flyby"],
        tmp.path(),
        2,
        &["no command `flyby`", "design, mc"],
    );
}

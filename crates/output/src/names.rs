//! The names a user gives things (TCMs, relay assets, stations) as they enter file names, CSV
//! column names and MCAP topics. Every such name is checked when the scenario loads
//! ([`check_name`]): at most [`MAX_NAME_CHARS`] characters, with a letter or digit, and
//! distinct from the others by its [`name_key`] — its letters and digits in lower case, the
//! coarsest of the forms a name takes in outputs (a plot stem `rx_power_green-bank`, a column
//! prefix `greenbank_`, a topic `/link/Green_Bank/margin`), so two accepted names never write
//! the same file, column or topic, and no file name outgrows the file system's limit.

/// The most characters of a name that enters file and topic names.
pub const MAX_NAME_CHARS: usize = 64;

/// A name's letters and digits (ASCII), in lower case: what tells two names apart.
pub fn name_key(name: &str) -> String {
    name.chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// Why `name` cannot name a thing in the outputs, given the [`name_key`]s of the names before
/// it (`seen`, to which its own is added): too long, without a letter or digit, or not distinct.
pub fn check_name(name: &str, seen: &mut std::collections::BTreeSet<String>) -> Option<String> {
    let key = name_key(name);
    if name.chars().count() > MAX_NAME_CHARS {
        Some(format!(
            "`{}…` has {} characters; a name has at most {MAX_NAME_CHARS} (it enters file names)",
            name.chars().take(16).collect::<String>(),
            name.chars().count()
        ))
    } else if key.is_empty() {
        Some(format!(
            "`{name}` has no letter or digit; a name needs one (it enters file names)"
        ))
    } else if !seen.insert(key.clone()) {
        Some(format!(
            "`{name}` is not distinct from an earlier name (letters and digits, ignoring case: \
             `{key}`); its files would overwrite the other's"
        ))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_must_be_short_have_a_letter_and_differ_by_their_key() {
        let mut seen = std::collections::BTreeSet::new();
        assert_eq!(check_name("MRO", &mut seen), None);
        assert_eq!(check_name("Green Bank", &mut seen), None);
        for clash in ["mro", "M-R-O", "green_bank", "GreenBank"] {
            let e = check_name(clash, &mut seen).expect("clash");
            assert!(e.contains("not distinct"), "{clash}: {e}");
        }
        for empty in ["...", "---", "", "  "] {
            let e = check_name(empty, &mut seen).expect("no letter");
            assert!(e.contains("no letter or digit"), "{empty:?}: {e}");
        }
        let long = "T".repeat(MAX_NAME_CHARS + 1);
        let e = check_name(&long, &mut seen).expect("long");
        assert!(e.contains("at most 64"), "{e}");
        assert_eq!(check_name(&"U".repeat(MAX_NAME_CHARS), &mut seen), None);
        assert_eq!(name_key("Effels-berg"), "effelsberg");
    }
}

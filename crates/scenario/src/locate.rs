//! Find the line of a dotted key in TOML text, for error messages.
//!
//! A small line scanner (not a TOML parser): it tracks `[table]` headers and matches
//! `key =` lines, which covers scenario files as marsnet writes and documents them (tables with
//! one key per line). The k-th (0-based) `[[name]]` table is `name[k]`, as validation names
//! it; a key inside an inline table (`od = { rho = 0.1 }`) is located at the line of `od =`.

/// 1-based line where `dotted` (e.g. `probe.beta_kg_m2`) is assigned in `text`, if found.
pub fn line_of_key(text: &str, dotted: &str) -> Option<usize> {
    let mut table = String::new();
    // Arrays of tables seen so far, by their resolved path (`orbiter`, `tcm[1].burn`), with
    // how many elements each has.
    let mut arrays: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            table = if line.starts_with("[[") {
                let name = line.trim_start_matches('[').split(']').next().unwrap_or("");
                let path = resolve(name, &arrays);
                let k = arrays.entry(path.clone()).or_insert(0);
                *k += 1;
                format!("{path}[{}]", *k - 1)
            } else {
                let name = line.trim_start_matches('[').split(']').next().unwrap_or("");
                resolve(name, &arrays)
            };
            if table == dotted {
                return Some(i + 1);
            }
            continue;
        }
        let Some((k, _)) = line.split_once('=') else {
            continue;
        };
        let k = k.trim().trim_matches('"');
        let full = if table.is_empty() {
            k.to_string()
        } else {
            format!("{table}.{k}")
        };
        if full == dotted
            || (line[line.find('=').unwrap_or(0)..]
                .trim_start_matches('=')
                .trim()
                .starts_with('{')
                && dotted.starts_with(&format!("{full}.")))
        {
            return Some(i + 1);
        }
    }
    None
}

/// A table header's dotted name as validation names it: every leading part that is an array
/// of tables seen so far means its last element, as in TOML (`[orbiter.receiver]` after two
/// `[[orbiter]]` is `orbiter[1].receiver`). The last part is left as written: an `[[array]]`
/// header's caller adds the new element's index.
fn resolve(name: &str, arrays: &std::collections::HashMap<String, usize>) -> String {
    let parts: Vec<&str> = name
        .split('.')
        .map(|p| p.trim().trim_matches('"'))
        .collect();
    let mut path = String::new();
    for (i, part) in parts.iter().enumerate() {
        if i > 0 {
            path.push('.');
        }
        path.push_str(part);
        if i + 1 < parts.len()
            && let Some(n) = arrays.get(&path)
        {
            path = format!("{path}[{}]", n - 1);
        }
    }
    path
}

/// The key assigned on 1-based `line` of `text` (the text before `=`), if that line assigns one.
pub(crate) fn key_on_line(text: &str, line: usize) -> Option<String> {
    let raw = text.lines().nth(line.checked_sub(1)?)?;
    let (k, _) = raw.split_once('=')?;
    let k = k.trim().trim_matches('"');
    (!k.is_empty() && !k.starts_with('#') && !k.starts_with('[')).then(|| k.to_string())
}

/// 1-based line of a byte offset.
pub(crate) fn line_of_offset(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plain tables, one key per line.
    const TABLES: &str = "a = 1\n[probe]\n# c\nbeta_kg_m2 = 10.0\n[entry]\nspeed_m_s = 6000\n";
    /// An array of tables with an inline table.
    const ARRAYS: &str = "[[tcm]]\nname = \"a\"\n[[tcm]]\nname = \"b\"\nod = { rho = 2 }\n";
    /// Sub-tables of array elements (`[orbiter.receiver]` is the last orbiter's), and an array
    /// nested in an array element.
    const SUBTABLES: &str = "[[orbiter]]\nname = \"MRO\"\n[orbiter.receiver]\nthreshold_dbm = -150\n\
        [[orbiter]]\nname = \"ODY\"\n[orbiter.receiver]\nthreshold_dbm = nan\n\
        [[orbiter.pass]]\nstart = 1\n[[orbiter.pass]]\nstart = 2\n[tcm.od]\nrho = 3\n";

    #[test]
    fn finds_keys_in_tables() {
        /// Dotted keys and the lines they are on.
        type Keys = &'static [(&'static str, Option<usize>)];
        let cases: [(&str, Keys); 4] = [
            (
                TABLES,
                &[
                    ("a", Some(1)),
                    ("probe.beta_kg_m2", Some(4)),
                    ("entry.speed_m_s", Some(6)),
                ],
            ),
            (TABLES, &[("entry", Some(5)), ("probe.speed_m_s", None)]),
            (
                ARRAYS,
                &[
                    ("tcm[0].name", Some(2)),
                    ("tcm[1].name", Some(4)),
                    ("tcm[1]", Some(3)),
                ],
            ),
            (ARRAYS, &[("tcm[1].od.rho", Some(5)), ("tcm[2].name", None)]),
        ];
        for (text, keys) in cases {
            for &(key, line) in keys {
                assert_eq!(line_of_key(text, key), line, "{key} in {text:?}");
            }
        }
        for (key, line) in [
            ("orbiter[0].receiver.threshold_dbm", Some(4)),
            ("orbiter[1].receiver.threshold_dbm", Some(8)),
            ("orbiter[1].name", Some(6)),
            ("orbiter[1].pass[0].start", Some(10)),
            ("orbiter[1].pass[1].start", Some(12)),
            ("orbiter[0].pass[0].start", None),
            ("tcm.od.rho", Some(14)),
        ] {
            assert_eq!(line_of_key(SUBTABLES, key), line, "{key} in SUBTABLES");
        }
        assert_eq!(key_on_line(TABLES, 4).as_deref(), Some("beta_kg_m2"));
        assert_eq!(key_on_line(TABLES, 3), None);
    }
}

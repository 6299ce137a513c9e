//! Find the line of a dotted key in TOML text, for error messages.
//!
//! A small line scanner (not a TOML parser): it tracks `[table]` headers and matches
//! `key =` lines, which covers scenario files as marsnet writes and documents them (tables with
//! one key per line). The k-th (0-based) `[[name]]` table is `name[k]`, as validation names
//! it; a key inside an inline table (`od = { rho = 0.1 }`) is located at the line of `od =`.

/// 1-based line where `dotted` (e.g. `probe.beta_kg_m2`) is assigned in `text`, if found.
pub fn line_of_key(text: &str, dotted: &str) -> Option<usize> {
    let mut table = String::new();
    let mut arrays: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            table = if line.starts_with("[[") {
                let name = line
                    .trim_matches(|c| c == '[' || c == ']')
                    .trim()
                    .to_string();
                let k = arrays.entry(name.clone()).or_insert(0);
                *k += 1;
                format!("{name}[{}]", *k - 1)
            } else {
                line.trim_start_matches('[')
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_string()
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
        assert_eq!(key_on_line(TABLES, 4).as_deref(), Some("beta_kg_m2"));
        assert_eq!(key_on_line(TABLES, 3), None);
    }
}

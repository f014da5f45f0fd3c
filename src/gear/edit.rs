//! A gear file with new values (the optimised or fitted keys): the original text with the keys
//! rewritten in place, so that its comments, units and layout survive. Each rewritten line
//! keeps the line it replaces as a comment above it; a key the file did not have goes after the
//! last key of its table. The positions come from the TOML parser's spans.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// One change: in the table at `table` (dotted path segments, array entries by index), the
/// first key present of `replaces` (the forms of one key, or of a group of alternatives)
/// becomes `line` (`key = value`); if none is present, `line` is added to the table.
pub struct Edit {
    /// Path of the table.
    pub table: Vec<String>,
    /// The keys it replaces.
    pub replaces: Vec<String>,
    /// The `key = value` written.
    pub line: String,
    /// A comment put above the line (without `#`), if any.
    pub comment: Option<String>,
}

/// `text` with `header` (comment lines, without `#`) on top and `edits` made.
pub fn edit(text: &str, header: &[String], edits: &[Edit]) -> Result<String, String> {
    let doc = DeTable::parse(text).map_err(|e| e.to_string())?.into_inner();
    let mut changes: Vec<(Range<usize>, String)> = Vec::new();
    for e in edits {
        let table =
            find_table(&doc, &e.table).ok_or_else(|| format!("no table {} in the gear file", e.table.join(".")))?;
        let comment = e.comment.as_ref().map_or(String::new(), |c| format!("# {c}\n"));
        let present = table.iter().find(|(k, _)| e.replaces.iter().any(|r| r == k.get_ref().as_ref()));
        match present {
            Some((k, v)) => {
                let (start, end) = (k.span().start, v.span().end);
                let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
                let line_end = text[end..].find('\n').map_or(text.len(), |i| end + i);
                let rest = text[end..line_end].trim();
                if text[line_start..start].trim().is_empty() && (rest.is_empty() || rest.starts_with('#')) {
                    let indent = &text[line_start..start];
                    let old: String = text[line_start..line_end]
                        .lines()
                        .map(|l| format!("{indent}# was: {}\n", l.trim_start()))
                        .collect();
                    let comment: String = comment.lines().map(|l| format!("{indent}{l}\n")).collect();
                    changes.push((line_start..line_end, format!("{old}{comment}{indent}{}", e.line)));
                } else {
                    // Inside an inline table or beside other keys: the value alone.
                    changes.push((start..end, e.line.clone()));
                }
            }
            None => {
                let last = table.iter().map(|(_, v)| v.span().end).max().ok_or_else(|| {
                    format!("the table {} of the gear file is empty: give the key there first", e.table.join("."))
                })?;
                let line_end = text[last..].find('\n').map_or(text.len(), |i| last + i);
                changes.push((line_end..line_end, format!("\n{comment}{}", e.line)));
            }
        }
    }
    changes.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = text.to_string();
    for (range, with) in changes {
        out.replace_range(range, &with);
    }
    let top: String =
        header.iter().map(|l| if l.is_empty() { "#\n".to_string() } else { format!("# {l}\n") }).collect();
    Ok(format!("{top}\n{out}"))
}

fn find_table<'a>(doc: &'a DeTable<'a>, path: &[String]) -> Option<&'a DeTable<'a>> {
    let mut cur = doc;
    let mut i = 0;
    while i < path.len() {
        cur = match cur.get(path[i].as_str())?.get_ref() {
            DeValue::Table(t) => t,
            DeValue::Array(a) => {
                let index: usize = path.get(i + 1)?.parse().ok()?;
                i += 1;
                match a.get(index)?.get_ref() {
                    DeValue::Table(t) => t,
                    _ => return None,
                }
            }
            _ => return None,
        };
        i += 1;
    }
    Some(cur)
}

/// `s` as a TOML basic string.
pub fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A number as TOML writes it back exactly (Rust's shortest round trip, always with a point or
/// an exponent, so that it reads as a float).
pub fn toml_float(x: f64) -> String {
    format!("{x:?}")
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "name = \"g\"\n\n[strut]\nhydraulic_area = \"1 in^2\"\norifice_area = \"0.1 in^2\"   # the plate\nmax_stroke = \"10 in\"\n\n[tire]\nloading = [{ coefficient = \"1 lb\", exponent = 1.3 }]\n";

    #[test]
    fn keys_are_rewritten_in_place_with_the_old_line_kept() {
        let edits = [
            Edit {
                table: vec!["strut".into()],
                replaces: vec!["orifice_area".into(), "metering_pin".into()],
                line: "metering_pin = { stroke_m = [0.0, 0.1], area_m2 = [1e-5, 2e-5] }".into(),
                comment: Some("optimised".into()),
            },
            Edit {
                table: vec!["strut".into()],
                replaces: vec!["air_volume".into()],
                line: "air_volume_m3 = 0.01".into(),
                comment: None,
            },
            Edit {
                table: vec!["tire".into(), "loading".into(), "0".into()],
                replaces: vec!["exponent".into()],
                line: "exponent = 1.5".into(),
                comment: None,
            },
        ];
        let out = edit(FILE, &["header".into()], &edits).unwrap();
        assert!(out.starts_with("# header\n"), "{out}");
        assert!(
            out.contains("# was: orifice_area = \"0.1 in^2\"   # the plate\n# optimised\nmetering_pin = {"),
            "{out}"
        );
        assert!(out.contains("max_stroke = \"10 in\"\nair_volume_m3 = 0.01\n"), "{out}");
        assert!(out.contains("{ coefficient = \"1 lb\", exponent = 1.5 }"), "{out}");
        let t: toml::Table = out.parse().unwrap();
        assert!(t["strut"].get("orifice_area").is_none());
    }

    #[test]
    fn floats_and_strings_read_back() {
        for x in [0.1, 1e-5, 5.189e-5, 1.0 / 3.0] {
            let t: toml::Table = format!("x = {}", toml_float(x)).parse().unwrap();
            assert_eq!(t["x"].as_float(), Some(x));
        }
        let t: toml::Table = format!("s = {}", toml_string("a \"b\" \\ \n")).parse().unwrap();
        assert_eq!(t["s"].as_str(), Some("a \"b\" \\ \n"));
    }
}

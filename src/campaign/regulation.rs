//! The `[regulation]` table of a campaign file, read and checked.
//!
//! ```toml
//! [regulation]
//! rule = "14 CFR 25.473(a)(2), (b); CS 25.473"   # the regulation and paragraph, as text
//! tag = "[V]"                                    # [V] verified, [D] derived, [U] unverified
//! kind = "limit"                                 # limit | reserve_energy | part23_limit | part23_reserve
//! notes = ["the sprung mass stands for the design landing weight"]   # optional
//! ```
//!
//! A campaign with this table also writes `compliance.json` (`regulation::compliance`). What each
//! kind checks is in `regulation::RegulationKind`; `plan` checks the campaign's lift against it.

use std::path::Path;

use toml::Value;

use super::distributions::{closest, show};
use super::error::CampaignError;
use crate::regulation::{Regulation, RegulationKind};

/// The keys of `[regulation]`.
const KEYS: [&str; 4] = ["rule", "tag", "kind", "notes"];

/// The confidence tags (docs/reference.md, Confidence tags).
const TAGS: [&str; 3] = ["[V]", "[D]", "[U]"];

/// Reads `[regulation]` of the campaign file `path`.
pub(crate) fn read_regulation(path: &Path, value: &Value) -> Result<Regulation, CampaignError> {
    let bad = |key: &str, problem: String| CampaignError::Bad {
        path: path.to_path_buf(),
        key: if key.is_empty() { "regulation".into() } else { format!("regulation.{key}") },
        problem,
    };
    let Value::Table(t) = value else {
        return Err(bad("", format!("expected a table [regulation] with rule, tag and kind, got {}", show(value))));
    };
    if let Some(k) = t.keys().find(|k| !KEYS.contains(&k.as_str())) {
        let hint = closest(&KEYS, k).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
        return Err(bad(k, format!("unknown key; {hint}[regulation] has {}", KEYS.join(", "))));
    }
    let text = |key: &str, example: &str| -> Result<String, CampaignError> {
        match t.get(key) {
            Some(Value::String(s)) if !s.trim().is_empty() => Ok(s.clone()),
            Some(Value::String(_)) => Err(bad(key, format!("must not be empty: write {key} = {example}"))),
            Some(v) => {
                Err(bad(key, format!("expected a string in quotes, such as {key} = {example}, got {}", show(v))))
            }
            None => Err(bad(key, format!("missing: add {key} = {example}"))),
        }
    };
    let rule = text("rule", "\"14 CFR 25.473(a)(2), (b)\"")?;
    let tag = text("tag", "\"[V]\"")?;
    if !TAGS.contains(&tag.as_str()) {
        return Err(bad(
            "tag",
            format!(
                "\"{tag}\" is not a tag: write \"[V]\" (verified in the cited text), \"[D]\" (derived) or \"[U]\" (unverified)"
            ),
        ));
    }
    let kinds: Vec<&str> = RegulationKind::ALL.iter().map(|k| k.as_str()).collect();
    let name = text("kind", "\"limit\"")?;
    let kind = RegulationKind::parse(&name).ok_or_else(|| {
        let hint = closest(&kinds, &name).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
        let list = kinds.iter().map(|k| format!("\"{k}\"")).collect::<Vec<_>>().join(", ");
        bad("kind", format!("unknown kind \"{name}\"; {hint}use one of {list}"))
    })?;
    let notes = match t.get("notes") {
        None => Vec::new(),
        Some(Value::Array(a)) => a
            .iter()
            .enumerate()
            .map(|(i, v)| match v {
                Value::String(s) => Ok(s.clone()),
                v => Err(bad(&format!("notes[{i}]"), format!("expected a string in quotes, got {}", show(v)))),
            })
            .collect::<Result<_, _>>()?,
        Some(v) => return Err(bad("notes", format!("expected an array of strings [\"...\"], got {}", show(v)))),
    };
    Ok(Regulation { rule, tag, kind, notes })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Regulation, String> {
        let t: toml::Table = text.parse().unwrap();
        read_regulation(Path::new("c.toml"), &t["regulation"]).map_err(|e| e.to_string())
    }

    #[test]
    fn a_full_table_reads() {
        let r = read(
            "[regulation]\nrule = \"14 CFR 25.723(b)\"\ntag = \"[V]\"\nkind = \"reserve_energy\"\nnotes = [\"a\"]",
        )
        .unwrap();
        assert_eq!(r.kind, RegulationKind::ReserveEnergy);
        assert_eq!((r.rule.as_str(), r.tag.as_str(), r.notes.len()), ("14 CFR 25.723(b)", "[V]", 1));
    }

    #[test]
    fn mistakes_name_the_key() {
        let base = "[regulation]\nrule = \"r\"\ntag = \"[V]\"\n";
        let e = read(&format!("{base}kind = \"reserve\"")).unwrap_err();
        assert!(e.contains("regulation.kind: unknown kind \"reserve\"; did you mean \"reserve_energy\"?"), "{e}");
        let e = read("[regulation]\nrule = \"r\"\nkind = \"limit\"").unwrap_err();
        assert!(e.contains("regulation.tag: missing"), "{e}");
        let e = read(&format!("{base}kind = \"limit\"\nnotes = [1]")).unwrap_err();
        assert!(e.contains("regulation.notes[0]: expected a string"), "{e}");
        let e = read("regulation = 3").unwrap_err();
        assert!(e.contains("regulation: expected a table"), "{e}");
    }
}

//! The house's rules, checked on the source: the top-level modules of `src/` depend on each other
//! without a cycle (campaign file -> plan -> engine -> outcomes -> statistics -> writers ->
//! report), so each can be read, tested and changed from the bottom up.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            out.extend(sources(&path));
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
    out
}

/// The top-level modules that `text` names through `crate::`, also inside `use crate::{a, b::c}`.
fn named_modules(text: &str) -> BTreeSet<String> {
    let ident = |s: &str| s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect::<String>();
    let mut out = BTreeSet::new();
    for (i, _) in text.match_indices("crate::") {
        let rest = &text[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // Top-level names of the group: after `{` and after each `,` at depth 0.
            let mut depth = 0;
            let mut start = true;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => start = true,
                    c if start && !c.is_whitespace() => {
                        out.insert(ident(&group[k..]));
                        start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.insert(ident(rest));
        }
    }
    out
}

/// The module graph of `src/`: each top-level module and the others its files name (comments
/// included: a doc link to a module is a dependency of the reader too).
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in sources(&src) {
        let rel = file.strip_prefix(&src).unwrap();
        let top = rel.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
        if ["lib", "main"].contains(&top.as_str()) {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let deps = graph.entry(top.clone()).or_default();
        deps.extend(named_modules(&text).into_iter().filter(|m| *m != top && !m.is_empty()));
    }
    graph
}

/// A cycle through `start`, if there is one: the modules in order.
fn cycle_from(graph: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    let mut stack = vec![(start.to_string(), vec![start.to_string()])];
    let mut seen = BTreeSet::new();
    while let Some((node, path)) = stack.pop() {
        for next in graph.get(&node).into_iter().flatten() {
            if next == start {
                return Some([path.clone(), vec![start.to_string()]].concat());
            }
            if seen.insert(next.clone()) {
                stack.push((next.clone(), [path.clone(), vec![next.clone()]].concat()));
            }
        }
    }
    None
}

#[test]
fn the_modules_depend_on_each_other_without_a_cycle() {
    let graph = graph();
    assert!(graph.len() > 10, "the source tree was read: {:?}", graph.keys());
    let cycles: Vec<String> = graph.keys().filter_map(|m| cycle_from(&graph, m)).map(|c| c.join(" -> ")).collect();
    assert!(cycles.is_empty(), "module cycles:\n{}", cycles.join("\n"));
}

#[test]
fn the_reader_of_module_names_finds_groups_and_paths() {
    let text = "use crate::a::b;\nuse crate::{c, d::{e, f}, g};\n// see crate::h\n";
    let names: Vec<String> = named_modules(text).into_iter().collect();
    assert_eq!(names, ["a", "c", "d", "g", "h"]);
}

/// The files a recipe of `docs/architecture.md` lists: the `- \`path\`` lines between its marker
/// and its first step.
fn recipe_files(recipe: &str, first_step: &str) -> BTreeSet<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/architecture.md")).unwrap();
    let marker = format!("<!-- recipe: {recipe} -->");
    let text = doc.split(marker.as_str()).nth(1).expect("the recipe is marked");
    text.split(first_step)
        .next()
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("- `")?.strip_suffix('`').map(str::to_string))
        .collect()
}

/// The files of the model's code (`src/`, `shaders/`; the tests and the validation rows aside)
/// that contain any of `needles`.
fn files_holding(needles: &[&str]) -> BTreeSet<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut holding = BTreeSet::new();
    for dir in ["src", "shaders"] {
        let mut files = sources(&root.join(dir));
        files.extend(
            std::fs::read_dir(root.join(dir))
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|x| x == "wgsl")),
        );
        for file in files {
            let rel = file.strip_prefix(root).unwrap().display().to_string();
            // The airplane campaign's columns (and its report) name each gear's drag
            // `<gear>_peak_drag_force_n`: the airframe's metric, not the single gear's that the
            // recipe adds.
            let aside = rel.starts_with("src/validate/")
                || rel.ends_with("/tests.rs")
                || rel == "src/run/airplane_cases.rs"
                || rel == "src/report/airplane.rs";
            let text = std::fs::read_to_string(&file).unwrap();
            if !aside && needles.iter().any(|n| text.contains(n)) {
                holding.insert(rel);
            }
        }
    }
    holding
}

/// The force-term recipe lists the files that hold the term it copies (`seal_friction`): the
/// recipe is current while that list is the files that do.
#[test]
fn the_force_term_recipe_names_the_files_that_hold_such_a_term() {
    let listed = recipe_files("force-term", "1. **The key.**");
    assert_eq!(
        listed,
        files_holding(&["seal_friction"]),
        "the files the recipe lists, and those that hold seal_friction"
    );
    assert!(listed.len() <= 5, "a constant force term touches at most 5 files: {listed:?}");
}

/// The metric recipe lists the files that hold the tracked peak it copies (the drag load: its
/// index `DRAG_FORCE` and its column `peak_drag_force_n`).
#[test]
fn the_metric_recipe_names_the_files_that_hold_such_a_metric() {
    let listed = recipe_files("metric", "1. **The row.**");
    let holding = files_holding(&["DRAG_FORCE", "peak_drag_force_n"]);
    assert_eq!(listed, holding, "the files the recipe lists, and those that hold the drag-load metric");
    assert!(listed.len() <= 3, "a metric touches at most 3 files: {listed:?}");
}

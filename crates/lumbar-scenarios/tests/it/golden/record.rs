//! The golden record's file format and its comparison.
//!
//! A record is a text file of `key = value` lines, one number (or flag, or string) a line, keys
//! readable without the code (`400 lb.70 deg.compression_lb.L5/S1`). It is produced from a
//! result's JSON serialisation (the output contract), so every field a user sees is recorded.
//! Numbers are written with Rust's shortest round-trip formatting: the file holds full f64
//! precision and parses back to the same bits.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use lumbar_anatomy::{Level, MuscleGroup};
use serde::Serialize;
use serde_json::Value;

/// The environment variable that re-records instead of checking.
pub(crate) const RECORD_VAR: &str = "LUMBAR_RECORD";

/// The one command that re-records every golden file (the record and the generated docs).
pub(crate) const RECORD_COMMAND: &str = "LUMBAR_RECORD=1 cargo test --workspace golden";

/// A recorded number passes when `|new - old| <= REL_TOL * max(|old|, 1)`: relative 1e-9 for
/// magnitudes of 1 and above in the field's unit (lb, in·lb, psi, fractions), absolute 1e-9
/// below, so that an exact zero activity may become 1e-15 psi without failing.
pub(crate) const REL_TOL: f64 = 1e-9;

/// Fields that measure the computation's cost, not the model: left out of the record (the
/// benchmarks watch them).
const COST_FIELDS: [&str; 2] = ["qp_solves", "evaluations"];

/// Whether this run re-records.
pub(crate) fn recording() -> bool {
    std::env::var_os(RECORD_VAR).is_some_and(|v| !v.is_empty() && v != "0")
}

/// The repository's root.
pub(crate) fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One recorded leaf.
#[derive(Clone, Debug, PartialEq)]
enum Leaf {
    Number(f64),
    /// A flag, a string (JSON-quoted) or `null`: compared exactly.
    Exact(String),
}

/// The lines of a record for `value`, every key prefixed with `prefix`.
pub(crate) fn lines<T: Serialize>(prefix: &str, value: &T) -> Vec<String> {
    let json = serde_json::to_value(value).expect("results serialise to JSON");
    let mut out = Vec::new();
    flatten(prefix, &json, &mut out);
    out
}

/// `prefix.key`; a key never holds the separator " = " (a case label "P3 = 0.19" becomes
/// "P3=0.19").
fn join(prefix: &str, key: &str) -> String {
    let key = key.replace(" = ", "=");
    if prefix.is_empty() {
        key
    } else {
        format!("{prefix}.{key}")
    }
}

fn number_label(v: &Value) -> String {
    v.as_f64().map_or_else(|| v.to_string(), |x| format!("{x}"))
}

/// A readable label for element `i` of an array of `n` elements.
fn element_label(item: &Value, i: usize, n: usize, numeric: bool) -> String {
    if let Value::Object(map) = item {
        let case = map.get("case").and_then(Value::as_str);
        if let Some(w) = map.get("weight_lb") {
            return format!("{} lb", number_label(w));
        }
        if let Some(d) = map.get("flexion_deg") {
            return match case {
                Some(c) => format!("{c} @ {} deg", number_label(d)),
                None => format!("{} deg", number_label(d)),
            };
        }
        if let Some(name) = map.get("name").and_then(Value::as_str) {
            return name.to_owned();
        }
    }
    if numeric && n == Level::ALL.len() {
        return Level::ALL[i].name().to_owned();
    }
    if numeric && n == MuscleGroup::ALL.len() {
        return MuscleGroup::ALL[i].name().to_owned();
    }
    format!("[{i}]")
}

fn flatten(prefix: &str, v: &Value, out: &mut Vec<String>) {
    match v {
        Value::Object(map) => {
            for (k, item) in map {
                if !COST_FIELDS.contains(&k.as_str()) {
                    flatten(&join(prefix, k), item, out);
                }
            }
        }
        Value::Array(items) => {
            let numeric = items.iter().all(Value::is_number);
            for (i, item) in items.iter().enumerate() {
                let label = element_label(item, i, items.len(), numeric);
                flatten(&join(prefix, &label), item, out);
            }
        }
        Value::Number(n) => {
            let x = n.as_f64().expect("a JSON number is an f64");
            assert!(x.is_finite(), "{prefix} = {x}: output must be finite");
            let text = if n.is_f64() {
                format!("{x:?}")
            } else {
                n.to_string()
            };
            out.push(format!("{prefix} = {text}"));
        }
        other => out.push(format!("{prefix} = {other}")),
    }
}

fn parse(text: &str) -> Vec<(String, Leaf)> {
    text.lines()
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let (k, v) = l
                .split_once(" = ")
                .unwrap_or_else(|| panic!("a record line is `key = value`: {l:?}"));
            let leaf = match v.parse::<f64>() {
                Ok(x) => Leaf::Number(x),
                Err(_) => Leaf::Exact(v.to_owned()),
            };
            (k.to_owned(), leaf)
        })
        .collect()
}

fn within_tolerance(old: f64, new: f64) -> bool {
    (new - old).abs() <= REL_TOL * old.abs().max(1.0)
}

/// The differences between two records, one readable line each.
fn differences(old: &str, new: &str) -> Vec<String> {
    let (old, new) = (parse(old), parse(new));
    let mut diffs = Vec::new();
    let new_map: std::collections::BTreeMap<&str, &Leaf> =
        new.iter().map(|(k, v)| (k.as_str(), v)).collect();
    let old_map: std::collections::BTreeMap<&str, &Leaf> =
        old.iter().map(|(k, v)| (k.as_str(), v)).collect();
    for (k, o) in &old {
        match new_map.get(k.as_str()) {
            None => diffs.push(format!("{k}: removed (was {o:?})")),
            Some(n) => match (o, *n) {
                (Leaf::Number(a), Leaf::Number(b)) if !within_tolerance(*a, *b) => {
                    let rel = if *a == 0.0 {
                        f64::INFINITY
                    } else {
                        b / a - 1.0
                    };
                    diffs.push(format!(
                        "{k}: old {a:?}, new {b:?}, relative change {rel:+.3e}"
                    ));
                }
                (Leaf::Number(_), Leaf::Number(_)) => {}
                (a, b) if a != b => diffs.push(format!("{k}: old {a:?}, new {b:?}")),
                _ => {}
            },
        }
    }
    for (k, n) in &new {
        if !old_map.contains_key(k.as_str()) {
            diffs.push(format!("{k}: added ({n:?})"));
        }
    }
    diffs
}

/// Checks (or, with `LUMBAR_RECORD=1`, writes) the record `fixtures/golden/{name}.txt`.
#[track_caller]
pub(crate) fn check(name: &str, what: &str, lines: &[String]) {
    let shown_path = format!("fixtures/golden/{name}.txt");
    let path = repo_root().join(&shown_path);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "# Golden record: {what}.\n# Produced by the code (crates/lumbar-scenarios/tests/it/golden/); never edit by hand.\n# Checked by `cargo test` to {REL_TOL:e} relative (absolute below 1). Re-record: {RECORD_COMMAND}"
    );
    for l in lines {
        text.push_str(l);
        text.push('\n');
    }
    let mut keys: Vec<&str> = lines.iter().filter_map(|l| l.split(" = ").next()).collect();
    keys.sort_unstable();
    if let Some(w) = keys.windows(2).find(|w| w[0] == w[1]) {
        panic!("{name}: the key {} is recorded twice", w[0]);
    }
    let old = match std::fs::read_to_string(&path) {
        Ok(old) => old,
        Err(_) if recording() => String::new(),
        Err(e) => panic!(
            "cannot read the golden record {shown_path}: {e}; record it with `{RECORD_COMMAND}`"
        ),
    };
    let diffs = differences(&old, &text);
    if recording() {
        if old != text {
            std::fs::write(&path, &text)
                .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
            eprintln!(
                "re-recorded {shown_path} ({} values moved beyond the tolerance)",
                diffs.len()
            );
        }
        return;
    }
    if !diffs.is_empty() {
        let shown: Vec<&str> = diffs.iter().take(40).map(String::as_str).collect();
        panic!(
            "{} values of {shown_path} moved beyond {REL_TOL:e} relative:\n  {}{}\nIf the change \
             is intended, re-record with `{RECORD_COMMAND}` and review the diff of fixtures/golden/.",
            diffs.len(),
            shown.join("\n  "),
            if diffs.len() > shown.len() {
                format!("\n  ... and {} more", diffs.len() - shown.len())
            } else {
                String::new()
            }
        );
    }
}

/// Checks (or re-records) the generated regions of a document: the text between
/// `<!-- generated: NAME ... -->` and `<!-- end generated: NAME -->` must equal `body`.
#[track_caller]
pub(crate) fn check_doc_region(doc: &str, name: &str, body: &str) {
    let path = repo_root().join(doc);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let begin = format!("<!-- generated: {name} (");
    let end = format!("<!-- end generated: {name} -->");
    let start = text
        .find(&begin)
        .unwrap_or_else(|| panic!("{doc} has no `{begin}...` marker"));
    let body_start = start + text[start..].find("-->\n").expect("marker closes") + 4;
    let body_end = text[body_start..]
        .find(&end)
        .map(|i| body_start + i)
        .unwrap_or_else(|| panic!("{doc} has no `{end}` marker"));
    let current = &text[body_start..body_end];
    if current == body {
        return;
    }
    if recording() {
        let updated = format!("{}{}{}", &text[..body_start], body, &text[body_end..]);
        std::fs::write(&path, updated)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        eprintln!("re-generated {doc}: {name}");
        return;
    }
    let changed: Vec<String> = current
        .lines()
        .zip(body.lines())
        .filter(|(a, b)| a != b)
        .take(10)
        .map(|(a, b)| format!("  committed: {a}\n  generated: {b}"))
        .collect();
    panic!(
        "{doc}, region {name}, differs from a fresh generation ({} vs {} lines):\n{}\n\
         Re-generate with `{RECORD_COMMAND}` and review the diff.",
        current.lines().count(),
        body.lines().count(),
        changed.join("\n")
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_moved_beyond_the_tolerance_is_named_with_old_new_and_relative_change() {
        let old = "# c\na.b = 100.0\nc = true\n";
        assert!(differences(old, "a.b = 100.00000001\nc = true\n").is_empty());
        let d = differences(old, "a.b = 100.001\nc = false\nd = 1\n");
        assert_eq!(d.len(), 3, "{d:?}");
        assert!(d[0].starts_with("a.b: old 100.0, new 100.001, relative change +1.000e-5"));
        assert!(d[1].starts_with("c: old"));
        assert!(d[2].starts_with("d: added"));
        // Below 1 the tolerance is absolute: a zero may become 1e-15.
        assert!(differences("x = 0.0\n", "x = 1e-15\n").is_empty());
        assert_eq!(differences("x = 0.0\n", "x = 1e-6\n").len(), 1);
    }

    #[test]
    fn numbers_round_trip_at_full_precision_with_readable_keys() {
        #[derive(Serialize)]
        struct P {
            flexion_deg: f64,
            compression_lb: [f64; 5],
            qp_solves: usize,
        }
        let p = vec![P {
            flexion_deg: 70.0,
            compression_lb: [0.1 + 0.2, 1.0, 2.0, 3.0, 1.0 / 3.0],
            qp_solves: 4,
        }];
        let l = lines("t", &p);
        assert_eq!(l.len(), 6, "{l:?}: the cost field is left out");
        assert_eq!(l[0], "t.70 deg.compression_lb.L1/L2 = 0.30000000000000004");
        let back = parse(&l.join("\n"));
        assert_eq!(back[4].1, Leaf::Number(1.0 / 3.0));
        assert_eq!(back[4].0, "t.70 deg.compression_lb.L5/S1");
    }
}

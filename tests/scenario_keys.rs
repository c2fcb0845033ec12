//! `trackdyn keys`: the declared schema lists every key that the shipped scenario and sweep
//! files use, each with a unit and a meaning; its JSON has exactly the fields `key`, `unit`,
//! `default`, `allowed`, `plausible`, `meaning`, `table`; and the unknown-key and other-kind
//! messages of a scenario are generated from the same declarations.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use toml::{Table, Value};
use trackdyn::scenario::schema;
use trackdyn::scenario::Scenario;

fn keys_json() -> Vec<serde_json::Value> {
    let out = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["keys", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice::<serde_json::Value>(&out.stdout)
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

fn toml_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            toml_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "toml") {
            found.push(path);
        }
    }
}

/// A scenario key path without list indices: `load.0.speed` -> `load.speed`.
fn without_indices(path: &str) -> String {
    path.split('.')
        .filter(|p| !p.bytes().all(|b| b.is_ascii_digit()))
        .collect::<Vec<_>>()
        .join(".")
}

/// Every key of a TOML table as a dotted path without indices (lists of tables walked).
fn leaf_keys(table: &Table, prefix: &str, out: &mut BTreeSet<String>) {
    for (k, v) in table {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(t) => leaf_keys(t, &path, out),
            Value::Array(items) if !items.is_empty() && items.iter().all(Value::is_table) => {
                for item in items {
                    leaf_keys(item.as_table().unwrap(), &path, out);
                }
            }
            _ => {
                out.insert(path);
            }
        }
    }
}

#[test]
fn every_key_of_the_shipped_scenarios_and_sweeps_is_listed_with_unit_and_meaning() {
    let listed = keys_json();
    let find = |key: &str| listed.iter().find(|k| k["key"] == key);
    let mut files = Vec::new();
    toml_files(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")),
        &mut files,
    );
    assert!(files.len() >= 20, "the shipped scenario files: {files:?}");
    let mut used = BTreeSet::new();
    for file in &files {
        let doc: Table = std::fs::read_to_string(file).unwrap().parse().unwrap();
        let mut keys = BTreeSet::new();
        leaf_keys(&doc, "", &mut keys);
        // A sweep's own keys under [sweep.set] and [sweep.parameters] name a key path as the
        // declarations do (`sweep.set.<key>`, `sweep.parameters.<key>.from`); the key paths a
        // sweep sets or varies are scenario keys.
        keys.retain(|k| !k.starts_with("sweep.set.") && !k.starts_with("sweep.parameters."));
        if let Some(sweep) = doc.get("sweep").and_then(Value::as_table) {
            for part in ["set", "parameters"] {
                if let Some(t) = sweep.get(part).and_then(Value::as_table) {
                    keys.extend(t.keys().map(|k| without_indices(k)));
                    for v in t.values() {
                        match v.as_table() {
                            Some(form) => {
                                keys.extend(form.keys().map(|f| format!("sweep.{part}.<key>.{f}")))
                            }
                            None => {
                                keys.insert(format!("sweep.{part}.<key>"));
                            }
                        }
                    }
                }
            }
        }
        used.extend(keys);
    }
    let mut missing = Vec::new();
    let mut checked = 0;
    for key in &used {
        checked += 1;
        match find(key) {
            None => missing.push(key.clone()),
            Some(k) => {
                for field in ["unit", "meaning"] {
                    assert!(
                        k[field].as_str().is_some_and(|s| !s.is_empty()),
                        "{key}: no {field} in {k}"
                    );
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "keys used but not declared: {missing:?}"
    );
    // The shipped files use most of the track, support and run keys (counted: 70 and more).
    assert!(checked > 70, "only {checked} keys checked");
    // The sweeps vary and set keys of the scenario schema.
    for key in ["pad.stiffness", "load.speed", "load.start", "time.duration"] {
        assert!(used.contains(key), "{key}");
        assert!(find(key).is_some(), "{key}");
    }
}

#[test]
fn every_listed_key_has_exactly_the_documented_fields_and_a_unit() {
    let listed = keys_json();
    assert_eq!(listed.len(), schema::all().count());
    let fields: BTreeSet<&str> = [
        "key",
        "unit",
        "default",
        "allowed",
        "plausible",
        "meaning",
        "table",
    ]
    .into_iter()
    .collect();
    let mut seen = BTreeSet::new();
    for k in &listed {
        let object = k.as_object().unwrap();
        let names: BTreeSet<&str> = object.keys().map(String::as_str).collect();
        assert_eq!(names, fields, "{k}");
        let key = k["key"].as_str().unwrap();
        assert!(seen.insert(key.to_string()), "{key} listed twice");
        let table = k["table"].as_str().unwrap();
        assert!(key.starts_with(&format!("{table}.")), "{key} in {table}");
        for f in ["unit", "default", "allowed", "meaning"] {
            assert!(!k[f].as_str().unwrap().is_empty(), "{key}: empty {f}");
        }
        assert!(k["plausible"].is_null() || k["plausible"].as_array().unwrap().len() == 2);
    }
    // A key as a sweep names it, with its declared unit and default.
    let k = listed
        .iter()
        .find(|k| k["key"] == "pad.temperature.value")
        .unwrap();
    assert_eq!(k["table"], "pad.temperature");
    assert_eq!(k["unit"], "degC");
    let k = listed.iter().find(|k| k["key"] == "time.beta").unwrap();
    assert_eq!(k["default"], "0.25");
    assert_eq!(k["unit"], "-");
}

const RUN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenarios/impulse_midspan.toml"
);

fn error_of(text: &str) -> String {
    Scenario::from_str(text, Path::new("s.toml"))
        .unwrap_err()
        .to_string()
}

/// The keys the declarations give a kind of `[[load]]` (besides `kind`), in their order.
fn load_keys(kind: &str) -> String {
    schema::all()
        .filter(|d| d.table == "load" && d.key != "kind")
        .filter(|d| d.kinds.is_empty() || d.kinds.contains(&kind))
        .map(|d| d.key)
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn unknown_keys_and_keys_of_another_kind_are_named_from_the_declarations() {
    let text = std::fs::read_to_string(RUN).unwrap();
    assert!(
        text.contains("kind = \"impulse\""),
        "the file has an impulse"
    );
    Scenario::from_str(&text, Path::new("s.toml")).unwrap();
    // The impulse takes what its declarations say: shape, peak, duration, at, rail.
    assert_eq!(load_keys("impulse"), "shape, peak, duration, at, rail");
    let line = |needle: &str| text.lines().position(|l| l.starts_with(needle)).unwrap() + 1;

    let typo = text.replacen("kind = \"impulse\"", "kind = \"impulse\"\npeek = 1.0", 1);
    let e = error_of(&typo);
    assert!(
        e.contains("unknown field `peek` in [load[0]]")
            && e.contains(&format!("at line {}", line("kind = \"impulse\"") + 1))
            && e.contains(&format!("an impulse load takes {}", load_keys("impulse"))),
        "{e}"
    );

    let other = text.replacen("kind = \"impulse\"", "kind = \"impulse\"\nspeed = 3.0", 1);
    let e = error_of(&other);
    assert!(
        e.contains("`load[0].speed`: 3.0")
            && e.contains("not a key of the impulse load (kind = \"impulse\")")
            && e.contains(&format!("an impulse load takes {}", load_keys("impulse"))),
        "{e}"
    );

    // A wrong type names the key, the value and the declared type and unit.
    let e = error_of(&text.replacen("[time]\n", "[time]\ngamma = \"half\"\n", 1));
    assert!(
        e.contains("`time.gamma`") && e.contains("\"half\"") && e.contains("a number [-]"),
        "{e}"
    );
    // An unknown top-level table.
    let e = error_of(&format!("{text}\n[colour]\nred = 1\n"));
    assert!(e.contains("unknown field `colour`"), "{e}");
}

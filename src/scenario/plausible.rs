//! Plausible values: every number of a scenario checked against the plausible range of its key
//! ([`KeyDecl::plausible`], from published track data: the sources are cited beside the
//! ranges in [`crate::scenario::schema`]), with the unit slip that would explain a value
//! outside it.
//!
//! A value outside its range is legal (a study may go there on purpose): it gives a
//! [`Warning::ImplausibleValue`], never an error. The unit slips tried are the common ones of
//! the key's SI unit ([`slips`]: N vs kN vs MN, m vs mm, km/h vs m/s, t vs kg, GPa vs Pa, cm^4
//! vs m^4, ...): the first that brings the value inside the range is named with the value in
//! SI ("pad.stiffness = 100 N/m is 1e5 below real pads (1e7–1e10 N/m): MN/m meant? 1e8 N/m").
//! A zero is never checked (it switches a feature off, and no unit slip changes it); a range
//! with a lower bound >= 0 is compared with the value's magnitude (a force downward or upward,
//! a dip or a bump).

use toml::{Table, Value};

use crate::scenario::schema::{Document, KeyDecl, Schema};
use crate::warning::{Implausible, UnitSlip, Warning};

/// The implausible values of a document, in the order of the file's tables and keys.
pub fn check(doc: &Document) -> Vec<Warning> {
    let mut out = Vec::new();
    walk(doc.schema(), doc.table(), "", "", &mut out);
    out
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn walk(schema: Schema, table: &Table, schema_table: &str, path: &str, out: &mut Vec<Warning>) {
    for (key, value) in table {
        let sub_table = join(schema_table, key);
        let sub_path = join(path, key);
        let is_table = schema.table(&sub_table).is_some();
        match value {
            Value::Table(t) if is_table => walk(schema, t, &sub_table, &sub_path, out),
            Value::Array(items) if is_table && items.iter().all(Value::is_table) => {
                for (i, item) in items.iter().enumerate() {
                    if let Value::Table(t) = item {
                        walk(schema, t, &sub_table, &format!("{sub_path}[{i}]"), out);
                    }
                }
            }
            _ => {
                if let Some(decl) = schema.key(schema_table, key) {
                    check_value(decl, &sub_path, value, out);
                }
            }
        }
    }
}

fn number(value: &Value) -> Option<f64> {
    match value {
        Value::Float(v) => Some(*v),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn check_value(decl: &KeyDecl, key_path: &str, value: &Value, out: &mut Vec<Warning>) {
    let Some(range) = decl.plausible else {
        return;
    };
    match value {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                if let Some(v) = number(item) {
                    out.extend(implausible(decl, &format!("{key_path}[{i}]"), v, range));
                }
            }
        }
        other => {
            if let Some(v) = number(other) {
                out.extend(implausible(decl, key_path, v, range));
            }
        }
    }
}

/// Whether `v` lies in `range` (by magnitude when the range starts at or above 0).
fn inside(v: f64, (lo, hi): (f64, f64)) -> bool {
    let v = if lo >= 0.0 { v.abs() } else { v };
    v >= lo && v <= hi
}

/// The warning for the value `v` of `decl` at `key_path`, `None` inside the range (or 0).
pub fn implausible(decl: &KeyDecl, key_path: &str, v: f64, range: (f64, f64)) -> Option<Warning> {
    if v == 0.0 || !v.is_finite() || inside(v, range) {
        return None;
    }
    let slip = slips(decl.unit)
        .iter()
        .map(|&(unit, scale, offset)| (unit, v * scale + offset))
        .find(|&(_, si)| inside(si, range))
        .map(|(unit, si_value)| UnitSlip {
            unit: unit.to_string(),
            si_value,
        });
    Some(Warning::ImplausibleValue(Implausible {
        key: key_path.to_string(),
        value: v,
        unit: decl.unit.to_string(),
        what: what(decl.table, decl.key).to_string(),
        range,
        slip,
    }))
}

/// What a table's ranges stand for, in messages ("is 1e5 below real pads").
fn what(table: &str, key: &str) -> &'static str {
    if key == "speed" {
        return "real trains";
    }
    match table {
        "pad" | "zone.pad" | "pad.branch" => "real pads",
        "pad.temperature" => "pads in service",
        "pad.preload" => "real fastenings",
        "rail" => "real rails",
        "sleeper" | "zone.sleeper" => "real sleepers",
        "ballast" | "zone.ballast" => "real ballast",
        "vehicle" => "real vehicles",
        "load" => "real loads",
        "contact" => "real wheel-rail contacts",
        "irregularity" => "real rail surfaces",
        "wheel_defect" => "real wheels",
        "hanging_sleeper" => "real hanging sleepers",
        "time" | "mesh" | "output" => "usual runs",
        _ => "real track",
    }
}

/// The common slips of an SI unit: (the unit meant, its factor to SI, offset), in order of
/// preference (the first that lands inside the range is named).
pub fn slips(unit: &str) -> &'static [(&'static str, f64, f64)] {
    match unit {
        "N/m" => &[
            ("MN/m", 1e6, 0.0),
            ("kN/m", 1e3, 0.0),
            ("GN/m", 1e9, 0.0),
            ("kN/mm", 1e6, 0.0),
        ],
        "N s/m" => &[("kN s/m", 1e3, 0.0), ("MN s/m", 1e6, 0.0)],
        "N/m^2" => &[("MN/m^2", 1e6, 0.0), ("kN/m^2", 1e3, 0.0)],
        "N s/m^2" => &[("kN s/m^2", 1e3, 0.0), ("MN s/m^2", 1e6, 0.0)],
        "Pa" => &[("GPa", 1e9, 0.0), ("MPa", 1e6, 0.0), ("kPa", 1e3, 0.0)],
        "m^4" => &[("cm^4", 1e-8, 0.0), ("mm^4", 1e-12, 0.0)],
        "m^2" => &[("cm^2", 1e-4, 0.0), ("mm^2", 1e-6, 0.0)],
        "kg/m" => &[("t/m", 1e3, 0.0), ("g/m", 1e-3, 0.0)],
        "kg" => &[("t", 1e3, 0.0), ("g", 1e-3, 0.0)],
        "kg m^2" => &[("t m^2", 1e3, 0.0)],
        "m" => &[
            ("mm", 1e-3, 0.0),
            ("µm", 1e-6, 0.0),
            ("cm", 1e-2, 0.0),
            ("km", 1e3, 0.0),
        ],
        "m/s" => &[("km/h", 1.0 / 3.6, 0.0), ("mm/s", 1e-3, 0.0)],
        "N" => &[("kN", 1e3, 0.0), ("MN", 1e6, 0.0)],
        "s" => &[("ms", 1e-3, 0.0), ("µs", 1e-6, 0.0)],
        "Hz" => &[("kHz", 1e3, 0.0)],
        "rad" => &[
            ("mrad", 1e-3, 0.0),
            ("deg", std::f64::consts::PI / 180.0, 0.0),
        ],
        "degC" => &[("K", 1.0, -273.15)],
        "J/mol" => &[("kJ/mol", 1e3, 0.0)],
        "N m/rad" => &[("MN m/rad", 1e6, 0.0), ("kN m/rad", 1e3, 0.0)],
        "N m s/rad" => &[("kN m s/rad", 1e3, 0.0)],
        "N/m^1.5" => &[("GN/m^1.5", 1e9, 0.0), ("MN/m^1.5", 1e6, 0.0)],
        _ => &[],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn warnings(text: &str) -> Vec<String> {
        let doc = Document::parse(text, Path::new("t.toml")).unwrap();
        check(&doc).iter().map(Warning::to_string).collect()
    }

    #[test]
    fn a_pad_in_newtons_per_metre_is_taken_for_mega_newtons_per_metre() {
        // Issue 20's first unit slip: a pad stiffness of 100 meant 100 MN/m.
        assert_eq!(
            warnings("[pad]\nstiffness = 100\n"),
            ["pad.stiffness = 100 N/m is 1e5 below real pads (1e7–1e10 N/m): MN/m meant? 1e8 N/m"]
        );
    }

    #[test]
    fn a_speed_in_km_per_hour_is_named_in_both_units() {
        let w = warnings("[[vehicle]]\nkind = \"wheel\"\nspeed = 120\n");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].starts_with("vehicle[0].speed = 120 m/s (432 km/h) is above real trains")
                && w[0].ends_with("km/h meant? 33.33 m/s"),
            "{w:?}"
        );
    }

    #[test]
    fn values_inside_their_ranges_and_zeros_do_not_warn() {
        let text = "[pad]\nstiffness = 1.2e8\ndamping = 0\n[[vehicle]]\nkind = \"wheel\"\n\
                    speed = 33.3\n[[zone]]\npad.stiffness = 5e8\n";
        assert_eq!(warnings(text), Vec::<String>::new());
    }

    #[test]
    fn list_entries_and_sub_tables_are_named_by_their_key_path() {
        let w = warnings(
            "[output]\nprobes = [0.0, 5000.0]\n[[zone]]\nfrom = 0\nto = 1\npad.stiffness = 50\n",
        );
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].starts_with("output.probes[1] = 5000 m"), "{w:?}");
        assert!(w[0].contains("mm meant? 5 m"), "{w:?}");
        assert!(w[1].starts_with("zone[0].pad.stiffness = 50 N/m"), "{w:?}");
    }

    #[test]
    fn a_temperature_in_kelvin_is_taken_back_to_celsius() {
        let w = warnings("[pad.temperature]\nvalue = 293.15\nreference = 20\n");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].ends_with("K meant? 20 degC"), "{w:?}");
    }
}

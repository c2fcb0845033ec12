//! Declarations of the tables that make a run's supports vary along the track: `[[zone]]`
//! (with its `pad.*`, `ballast.*`, `sleeper.*` keys), `[variation]`, `[[hanging_sleeper]]`.

use super::{Allowed, Family, KeyDecl, TableDecl, ValueKind};

const fn table(name: &'static str, meaning: &'static str) -> TableDecl {
    TableDecl {
        name,
        selector: None,
        noun: "",
        array: false,
        kinds: &[],
        meaning,
    }
}

/// The ramps of `[[zone]] ramp`.
pub const RAMPS: &[&str] = &["step", "linear", "cosine"];
/// The distributions of `[variation] distribution`.
pub const DISTRIBUTIONS: &[&str] = &["lognormal"];

static TABLES: &[TableDecl] = &[
    TableDecl {
        array: true,
        ..table(
            "zone",
            "a stretch of track whose supports differ from the uniform tables",
        )
    },
    table("zone.pad", "the pad of a zone"),
    table("zone.ballast", "the ballast of a zone"),
    table("zone.sleeper", "the sleepers of a zone"),
    table(
        "variation",
        "random scatter of the support stiffness per sleeper",
    ),
    TableDecl {
        array: true,
        ..table(
            "hanging_sleeper",
            "a sleeper hanging above its ballast by a gap",
        )
    },
];

// Plausible ranges (warnings only): the pad, ballast and sleeper ranges of the track tables
// (`schema::track`); positions within 2 km of x = 0 (a model is a few hundred metres long); gaps
// of hanging sleepers up to 20 mm (measured gaps are 0.5-5 mm).
static KEYS: &[KeyDecl] = &[
    // [[zone]]
    KeyDecl::new("zone", "from", "m", "start of the zone (with to)")
        .optional()
        .plausible(-2.0e3, 2.0e3),
    KeyDecl::new("zone", "to", "m", "end of the zone (with from)")
        .optional()
        .plausible(-2.0e3, 2.0e3),
    KeyDecl::new(
        "zone",
        "sleepers",
        "count",
        "[first, last] sleeper indices of the zone (0 is the middle sleeper), instead of from/to",
    )
    .of(ValueKind::IntList)
    .optional(),
    KeyDecl::new(
        "zone",
        "ramp",
        "name",
        "transition from the surrounding track into the zone",
    )
    .of(ValueKind::Choice(RAMPS))
    .or("\"step\""),
    KeyDecl::new(
        "zone",
        "ramp_length",
        "m",
        "length of a linear or cosine ramp",
    )
    .or("0")
    .plausible(0.0, 5.0e2),
    KeyDecl::new(
        "zone.pad",
        "stiffness",
        "N/m",
        "pad stiffness per rail seat in the zone",
    )
    .optional()
    .plausible(1.0e7, 1.0e10),
    KeyDecl::new(
        "zone.pad",
        "damping",
        "N s/m",
        "pad viscous damping per rail seat in the zone",
    )
    .optional()
    .plausible(1.0e3, 1.0e6),
    KeyDecl::new(
        "zone.ballast",
        "stiffness",
        "N/m",
        "ballast stiffness under the whole sleeper in the zone",
    )
    .optional()
    .plausible(5.0e6, 2.0e9),
    KeyDecl::new(
        "zone.ballast",
        "damping",
        "N s/m",
        "ballast viscous damping under the whole sleeper in the zone",
    )
    .optional()
    .plausible(1.0e3, 1.0e6),
    KeyDecl::new(
        "zone.sleeper",
        "mass",
        "kg",
        "mass of the whole sleeper in the zone",
    )
    .optional()
    .plausible(30.0, 500.0),
    // [variation]
    KeyDecl::new(
        "variation",
        "distribution",
        "name",
        "distribution of the stiffness factors (mean 1)",
    )
    .of(ValueKind::Choice(DISTRIBUTIONS))
    .or("\"lognormal\""),
    KeyDecl::new(
        "variation",
        "cov",
        "-",
        "coefficient of variation of the factors",
    )
    .allow(Allowed::NonNegative),
    KeyDecl::new(
        "variation",
        "correlation_length",
        "m",
        "correlation length of the factors along the track (0: independent sleepers)",
    )
    .or("0")
    .allow(Allowed::NonNegative)
    .plausible(0.0, 1.0e2),
    KeyDecl::new("variation", "seed", "-", "seed of the random generator")
        .of(ValueKind::Int)
        .or("1")
        .allow(Allowed::Rule("an integer >= 0")),
    KeyDecl::new(
        "variation",
        "apply_to",
        "name",
        "what scatters: a list of \"ballast.stiffness\", \"pad.stiffness\"",
    )
    .of(ValueKind::TextList)
    .or("[\"ballast.stiffness\", \"pad.stiffness\"]"),
    // [[hanging_sleeper]]
    KeyDecl::new(
        "hanging_sleeper",
        "sleeper",
        "count",
        "index of the hanging sleeper (0 is the middle sleeper)",
    )
    .of(ValueKind::Int),
    KeyDecl::new(
        "hanging_sleeper",
        "gap",
        "m",
        "gap the sleeper moves down before its ballast carries it",
    )
    .allow(Allowed::NonNegative)
    .plausible(1.0e-6, 2.0e-2),
    KeyDecl::new(
        "hanging_sleeper",
        "tensionless",
        "bool",
        "the ballast pushes but never pulls (the only choice)",
    )
    .of(ValueKind::Bool)
    .or("true"),
];

/// The supports family.
pub static FAMILY: Family = Family {
    name: "supports",
    tables: TABLES,
    keys: KEYS,
};

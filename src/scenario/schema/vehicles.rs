//! Declarations of the vehicle tables of a run: `[[vehicle]]` (kinds wheel, quarter-car, car),
//! `[contact]` (models hertz, linear), `[[irregularity]]` (kinds sinusoid, spectrum, profile,
//! dipped-joint) and `[[wheel_defect]]` (kind flat), read by
//! [`crate::scenario::vehicles::read_vehicle_tables`].
//!
//! On a one-rail track a vehicle is the **per-rail half** of a real one (half the body and
//! bogie masses and inertias, one wheel per axle, one primary spring per wheel, one secondary
//! spring per bogie side); on a two-rail track the same tables describe the whole vehicle, its
//! per-rail half mirrored. Sign: a positive irregularity raises the rail surface.

use super::{Allowed, DefaultValue, Family, KeyDecl, TableDecl, ValueKind};

/// The kinds of `[[vehicle]] kind`.
pub const VEHICLE_KINDS: &[&str] = &["wheel", "quarter-car", "car"];
/// The models of `[contact] model`.
pub const CONTACT_MODELS: &[&str] = &["hertz", "linear"];
/// The kinds of `[[irregularity]] kind`.
pub const IRREGULARITY_KINDS: &[&str] = &["sinusoid", "spectrum", "profile", "dipped-joint"];
/// The shapes of a dipped joint.
pub const DIP_SHAPES: &[&str] = &["cosine", "v"];
/// The rails of `[[irregularity]] rail`.
pub const IRREGULARITY_RAILS: &[&str] = &["left", "right", "both"];
/// The kinds of `[[wheel_defect]] kind`.
pub const WHEEL_DEFECT_KINDS: &[&str] = &["flat"];
/// The shapes of a wheel flat.
pub const FLAT_SHAPES: &[&str] = &["new", "rounded"];

const SUSPENDED: &[&str] = &["quarter-car", "car"];
const CAR: &[&str] = &["car"];

const fn table(name: &'static str, selector: &'static str, meaning: &'static str) -> TableDecl {
    TableDecl {
        name,
        selector: Some(selector),
        noun: "",
        array: true,
        kinds: &[],
        meaning,
    }
}

/// A required number of `table` in `unit`, for every kind, allowing `allowed`.
const fn number(
    table: &'static str,
    key: &'static str,
    unit: &'static str,
    allowed: Allowed,
    meaning: &'static str,
) -> KeyDecl {
    KeyDecl {
        table,
        key,
        unit,
        value: ValueKind::Float,
        default: DefaultValue::Required,
        allowed,
        plausible: None,
        kinds: &[],
        meaning,
    }
}

/// The choice `key` of `table` among `names`.
const fn choice(
    table: &'static str,
    key: &'static str,
    names: &'static [&'static str],
    default: DefaultValue,
    meaning: &'static str,
) -> KeyDecl {
    KeyDecl {
        unit: "name",
        value: ValueKind::Choice(names),
        default,
        allowed: Allowed::Any,
        ..number(table, key, "name", Allowed::Any, meaning)
    }
}

const POSITIVE: Allowed = Allowed::Positive;
const NON_NEGATIVE: Allowed = Allowed::NonNegative;

static TABLES: &[TableDecl] = &[
    table("vehicle", "kind", "a vehicle on the rail (one per table)"),
    TableDecl {
        array: false,
        noun: "contact",
        ..table(
            "contact",
            "model",
            "the wheel-rail contact law, the same for every wheel",
        )
    },
    table(
        "irregularity",
        "kind",
        "a part of the rail's surface under the wheels (they add up)",
    ),
    table(
        "wheel_defect",
        "kind",
        "a defect of one wheel of one vehicle",
    ),
];

static KEYS: &[KeyDecl] = &[
    // [[vehicle]]: the order of declaration is the order of "a car takes ...".
    choice(
        "vehicle",
        "kind",
        VEHICLE_KINDS,
        DefaultValue::Required,
        "kind of vehicle",
    ),
    number(
        "vehicle",
        "speed",
        "m/s",
        Allowed::Rule("must be a finite number > 0 [m/s] (vehicles move towards +x)"),
        "speed",
    ),
    number(
        "vehicle",
        "start",
        "m",
        Allowed::Rule("must be a finite position [m]"),
        "position of the leading wheel at t = 0",
    ),
    KeyDecl {
        default: DefaultValue::Value("9.81"),
        ..number("vehicle", "gravity", "m/s^2", POSITIVE, "gravity")
    },
    number(
        "vehicle",
        "unsprung_mass",
        "kg",
        POSITIVE,
        "mass of one wheel, with its share of the axle",
    ),
    KeyDecl {
        kinds: &["wheel"],
        ..number(
            "vehicle",
            "static_load",
            "N",
            POSITIVE,
            "the total static wheel load (static_load - m g is carried as a constant force)",
        )
    },
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "primary_stiffness",
            "N/m",
            POSITIVE,
            "primary suspension stiffness per wheel",
        )
    },
    KeyDecl {
        kinds: SUSPENDED,
        default: DefaultValue::Value("0"),
        ..number(
            "vehicle",
            "primary_damping",
            "N s/m",
            NON_NEGATIVE,
            "primary suspension damping per wheel",
        )
    },
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "bogie_mass",
            "kg",
            POSITIVE,
            "mass of one bogie (of a quarter-car: its share)",
        )
    },
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "bogie_pitch_inertia",
            "kg m^2",
            POSITIVE,
            "pitch inertia of one bogie",
        )
    },
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "secondary_stiffness",
            "N/m",
            POSITIVE,
            "secondary suspension stiffness, per bogie (of a quarter-car: per wheel)",
        )
    },
    KeyDecl {
        kinds: SUSPENDED,
        default: DefaultValue::Value("0"),
        ..number(
            "vehicle",
            "secondary_damping",
            "N s/m",
            NON_NEGATIVE,
            "secondary suspension damping, per bogie (of a quarter-car: per wheel)",
        )
    },
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "body_mass",
            "kg",
            POSITIVE,
            "mass of the body (of a quarter-car: its share)",
        )
    },
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "body_pitch_inertia",
            "kg m^2",
            POSITIVE,
            "pitch inertia of the body",
        )
    },
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "bogie_spacing",
            "m",
            POSITIVE,
            "distance between the bogie centres",
        )
    },
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "wheelbase",
            "m",
            Allowed::Rule("must be a finite number > 0 [m], shorter than bogie_spacing"),
            "distance between the wheels of a bogie",
        )
    },
    KeyDecl {
        kinds: CAR,
        unit: "count",
        value: ValueKind::Int,
        default: DefaultValue::Value("1"),
        allowed: Allowed::IntAtLeast(1),
        ..number(
            "vehicle",
            "cars",
            "count",
            Allowed::Any,
            "number of equal cars of a train",
        )
    },
    KeyDecl {
        kinds: CAR,
        default: DefaultValue::Derived("required for cars > 1"),
        ..number(
            "vehicle",
            "car_spacing",
            "m",
            Allowed::Rule("must be longer than a car (bogie_spacing + wheelbase) [m]"),
            "distance between the centres of neighbouring cars of a train",
        )
    },
    // [contact]
    choice(
        "contact",
        "model",
        CONTACT_MODELS,
        DefaultValue::Value("\"hertz\""),
        "the contact law of every wheel",
    ),
    KeyDecl {
        kinds: &["hertz"],
        default: DefaultValue::Derived("from wheel_radius"),
        ..number(
            "contact",
            "hertz_constant",
            "N/m^1.5",
            POSITIVE,
            "Hertz constant C_H of F = C_H delta^(3/2)",
        )
    },
    KeyDecl {
        kinds: &["hertz"],
        default: DefaultValue::Value("0.46"),
        ..number(
            "contact",
            "wheel_radius",
            "m",
            POSITIVE,
            "wheel radius giving C_H = (3.86e-8 R^-0.115)^(-3/2) (new tread, Jenkins et al. 1974)",
        )
    },
    KeyDecl {
        kinds: &["linear"],
        ..number(
            "contact",
            "stiffness",
            "N/m",
            POSITIVE,
            "linear contact stiffness",
        )
    },
    KeyDecl {
        kinds: &["linear"],
        unit: "bool",
        value: ValueKind::Bool,
        default: DefaultValue::Value("false"),
        ..number(
            "contact",
            "tension",
            "bool",
            Allowed::Any,
            "may the linear contact pull",
        )
    },
    // [[irregularity]]
    choice(
        "irregularity",
        "kind",
        IRREGULARITY_KINDS,
        DefaultValue::Required,
        "kind of irregularity",
    ),
    KeyDecl {
        kinds: &["sinusoid"],
        ..number(
            "irregularity",
            "wavelength",
            "m",
            POSITIVE,
            "wavelength of the sinusoid",
        )
    },
    KeyDecl {
        kinds: &["sinusoid"],
        ..number(
            "irregularity",
            "amplitude",
            "m",
            Allowed::Finite,
            "amplitude of the sinusoid (half the peak-to-peak height)",
        )
    },
    KeyDecl {
        kinds: &["sinusoid"],
        default: DefaultValue::None,
        ..number(
            "irregularity",
            "from",
            "m",
            Allowed::Rule("must be a finite position [m]"),
            "start of the sinusoid (phase 0 there); unbounded when absent",
        )
    },
    KeyDecl {
        kinds: &["sinusoid"],
        default: DefaultValue::None,
        ..number(
            "irregularity",
            "to",
            "m",
            Allowed::Rule("must be a finite position [m] after from"),
            "end of the sinusoid; unbounded when absent",
        )
    },
    KeyDecl {
        kinds: &["spectrum"],
        unit: "name",
        value: ValueKind::Text,
        ..number(
            "irregularity",
            "standard",
            "name",
            Allowed::Rule(
                "\"iso3095-limit\", \"fra-class-1\" .. \"fra-class-6\", \"german-low\" or \
                 \"german-high\"",
            ),
            "the standard spectrum of the random profile",
        )
    },
    KeyDecl {
        kinds: &["spectrum"],
        default: DefaultValue::Derived("the standard's fitted range"),
        ..number(
            "irregularity",
            "shortest_wavelength",
            "m",
            POSITIVE,
            "shortest wavelength of the random profile",
        )
    },
    KeyDecl {
        kinds: &["spectrum"],
        default: DefaultValue::Derived("the standard's fitted range"),
        ..number(
            "irregularity",
            "longest_wavelength",
            "m",
            POSITIVE,
            "longest wavelength of the random profile",
        )
    },
    KeyDecl {
        kinds: &["spectrum"],
        unit: "-",
        value: ValueKind::Int,
        default: DefaultValue::Value("0"),
        allowed: Allowed::IntAtLeast(0),
        ..number(
            "irregularity",
            "seed",
            "-",
            Allowed::Any,
            "seed of the random phases",
        )
    },
    KeyDecl {
        kinds: &["profile"],
        unit: "path",
        value: ValueKind::Path,
        ..number(
            "irregularity",
            "file",
            "path",
            Allowed::Any,
            "CSV file of x [m], r [m] (a relative path is taken from the scenario's folder)",
        )
    },
    KeyDecl {
        kinds: &["dipped-joint"],
        ..number(
            "irregularity",
            "at",
            "m",
            Allowed::Finite,
            "position of the joint",
        )
    },
    KeyDecl {
        kinds: &["dipped-joint"],
        default: DefaultValue::Derived("give depth or angle"),
        ..number(
            "irregularity",
            "depth",
            "m",
            Allowed::Any,
            "depth of the dip at the joint",
        )
    },
    KeyDecl {
        kinds: &["dipped-joint"],
        ..number(
            "irregularity",
            "half_width",
            "m",
            POSITIVE,
            "reach of the dip on each side of the joint",
        )
    },
    KeyDecl {
        kinds: &["dipped-joint"],
        default: DefaultValue::Derived("give depth or angle"),
        ..number(
            "irregularity",
            "angle",
            "rad",
            Allowed::Any,
            "total kink angle 2 alpha of the dip at the joint",
        )
    },
    KeyDecl {
        kinds: &["dipped-joint"],
        ..choice(
            "irregularity",
            "shape",
            DIP_SHAPES,
            DefaultValue::Value("\"cosine\""),
            "shape of the dip: Kabo et al. 2006's cosine, or a V",
        )
    },
    choice(
        "irregularity",
        "rail",
        IRREGULARITY_RAILS,
        DefaultValue::Value("\"both\""),
        "two-rail tracks: the rail it is on (both: the same profile on each rail)",
    ),
    // [[wheel_defect]]
    choice(
        "wheel_defect",
        "kind",
        WHEEL_DEFECT_KINDS,
        DefaultValue::Required,
        "kind of defect",
    ),
    KeyDecl {
        unit: "-",
        value: ValueKind::Int,
        default: DefaultValue::Value("0"),
        ..number(
            "wheel_defect",
            "vehicle",
            "-",
            Allowed::Any,
            "index of the [[vehicle]] table (0-based, as vehicle[0] in messages)",
        )
    },
    KeyDecl {
        unit: "-",
        value: ValueKind::Int,
        default: DefaultValue::Value("1"),
        ..number(
            "wheel_defect",
            "wheel",
            "-",
            Allowed::Any,
            "the wheel, counted from the leading one (1-based)",
        )
    },
    number(
        "wheel_defect",
        "length",
        "m",
        Allowed::Rule("must be a finite number > 0 [m] that fits the wheel"),
        "chord of a new flat, or length of a rounded one",
    ),
    choice(
        "wheel_defect",
        "shape",
        FLAT_SHAPES,
        DefaultValue::Value("\"new\""),
        "a new flat (pivots about its edges) or a rounded one",
    ),
    number(
        "wheel_defect",
        "wheel_radius",
        "m",
        POSITIVE,
        "radius of the wheel",
    ),
    KeyDecl {
        default: DefaultValue::Value("0"),
        ..number(
            "wheel_defect",
            "angle",
            "rad",
            Allowed::Rule("must be in [0, 2 pi) rad"),
            "turn of the wheel before the flat's centre first reaches the rail",
        )
    },
];

/// The vehicle tables and their keys.
pub static FAMILY: Family = Family {
    name: "vehicles",
    tables: TABLES,
    keys: KEYS,
};

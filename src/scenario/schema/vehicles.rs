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

// Plausible ranges (warnings only) from published vehicle and contact data: speeds up to
// 100 m/s (the fastest service trains run at 350 km/h = 97 m/s); static wheel loads 1-250 kN
// (a 25 t axle load is 123 kN per wheel, heavy haul 40 t: 196 kN); unsprung masses 100-2500 kg
// per wheel (a wheelset is 1-2.5 t); primary suspensions 0.1-50 MN/m per wheel, secondary
// 0.1-50 MN/m; bogies 0.3-10 t, car bodies up to 120 t; bogie spacings 5-25 m, wheelbases
// 1.5-4 m (Knothe & Grassie 1993; Thompson, "Railway Noise and Vibration" 2009; Iwnicki,
// "Handbook of Railway Vehicle Dynamics" 2006); the Hertz constant of a 0.46 m wheel 1.15e11
// N/m^1.5 (Jenkins et al. 1974), wheel radii 0.25-0.65 m; roughness amplitudes 0.1 um-20 mm
// (ISO 3095 limit spectrum up to long-wave geometry), dipped joints 0.01-20 mm deep and
// 0.1-50 mrad (Kabo et al. 2006; Jenkins et al. 1974), wheel flats 5-150 mm long.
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
    )
    .plausible(0.1, 1.0e2),
    number(
        "vehicle",
        "start",
        "m",
        Allowed::Rule("must be a finite position [m]"),
        "position of the leading wheel at t = 0",
    )
    .plausible(-2.0e3, 2.0e3),
    KeyDecl {
        default: DefaultValue::Value("9.81"),
        ..number("vehicle", "gravity", "m/s^2", POSITIVE, "gravity")
    }
    .plausible(9.7, 9.9),
    number(
        "vehicle",
        "unsprung_mass",
        "kg",
        POSITIVE,
        "mass of one wheel, with its share of the axle",
    )
    .plausible(1.0e2, 2.5e3),
    KeyDecl {
        kinds: &["wheel"],
        ..number(
            "vehicle",
            "static_load",
            "N",
            POSITIVE,
            "the total static wheel load (static_load - m g is carried as a constant force)",
        )
    }
    .plausible(1.0e3, 2.5e5),
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "primary_stiffness",
            "N/m",
            POSITIVE,
            "primary suspension stiffness per wheel",
        )
    }
    .plausible(1.0e5, 5.0e7),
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
    }
    .plausible(1.0e2, 1.0e6),
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "bogie_mass",
            "kg",
            POSITIVE,
            "mass of one bogie (of a quarter-car: its share)",
        )
    }
    .plausible(3.0e2, 1.0e4),
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "bogie_pitch_inertia",
            "kg m^2",
            POSITIVE,
            "pitch inertia of one bogie",
        )
    }
    .plausible(1.0e2, 1.0e4),
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "secondary_stiffness",
            "N/m",
            POSITIVE,
            "secondary suspension stiffness, per bogie (of a quarter-car: per wheel)",
        )
    }
    .plausible(1.0e5, 5.0e7),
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
    }
    .plausible(1.0e2, 1.0e6),
    KeyDecl {
        kinds: SUSPENDED,
        ..number(
            "vehicle",
            "body_mass",
            "kg",
            POSITIVE,
            "mass of the body (of a quarter-car: its share)",
        )
    }
    .plausible(5.0e2, 1.2e5),
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "body_pitch_inertia",
            "kg m^2",
            POSITIVE,
            "pitch inertia of the body",
        )
    }
    .plausible(1.0e4, 1.0e7),
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "bogie_spacing",
            "m",
            POSITIVE,
            "distance between the bogie centres",
        )
    }
    .plausible(5.0, 25.0),
    KeyDecl {
        kinds: CAR,
        ..number(
            "vehicle",
            "wheelbase",
            "m",
            Allowed::Rule("must be a finite number > 0 [m], shorter than bogie_spacing"),
            "distance between the wheels of a bogie",
        )
    }
    .plausible(1.5, 4.0),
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
    }
    .plausible(10.0, 40.0),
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
    }
    .plausible(5.0e10, 3.0e11),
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
    }
    .plausible(0.25, 0.65),
    KeyDecl {
        kinds: &["linear"],
        ..number(
            "contact",
            "stiffness",
            "N/m",
            POSITIVE,
            "linear contact stiffness",
        )
    }
    .plausible(1.0e8, 1.0e10),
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
    }
    .plausible(5.0e-3, 3.0e2),
    KeyDecl {
        kinds: &["sinusoid"],
        ..number(
            "irregularity",
            "amplitude",
            "m",
            Allowed::Finite,
            "amplitude of the sinusoid (half the peak-to-peak height)",
        )
    }
    .plausible(1.0e-7, 2.0e-2),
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
    }
    .plausible(-2.0e3, 2.0e3),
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
    }
    .plausible(-2.0e3, 2.0e3),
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
    }
    .plausible(5.0e-3, 3.0e2),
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
    }
    .plausible(5.0e-3, 3.0e2),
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
    }
    .plausible(-2.0e3, 2.0e3),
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
    }
    .plausible(1.0e-5, 2.0e-2),
    KeyDecl {
        kinds: &["dipped-joint"],
        ..number(
            "irregularity",
            "half_width",
            "m",
            POSITIVE,
            "reach of the dip on each side of the joint",
        )
    }
    .plausible(5.0e-2, 3.0),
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
    }
    .plausible(1.0e-4, 5.0e-2),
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
    )
    .plausible(5.0e-3, 0.15),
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
    )
    .plausible(0.25, 0.65),
    KeyDecl {
        default: DefaultValue::Value("0"),
        ..number(
            "wheel_defect",
            "angle",
            "rad",
            Allowed::Rule("must be in [0, 2 pi) rad"),
            "turn of the wheel before the flat's centre first reaches the rail",
        )
    }
    .plausible(0.0, std::f64::consts::TAU),
];

/// The vehicle tables and their keys.
pub static FAMILY: Family = Family {
    name: "vehicles",
    tables: TABLES,
    keys: KEYS,
};

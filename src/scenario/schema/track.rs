//! Declarations of the track tables: `[track]`, `[rail]`, `[pad]` (with `[[pad.branch]]`,
//! `[pad.temperature]`, `[pad.preload]`), `[sleeper]`, `[ballast]`.

use super::{Allowed, DefaultValue, Family, KeyDecl, TableDecl, ValueKind};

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

/// The pad laws of `[pad] model`.
pub const PAD_MODELS: &[&str] = &["kelvin-voigt", "maxwell", "fractional-zener", "table"];
/// The beam theories of `[rail] beam`.
pub const BEAMS: &[&str] = &["euler-bernoulli", "timoshenko"];
/// The static curves of `[pad.preload] law`.
pub const PRELOAD_LAWS: &[&str] = &["exponential", "power", "table"];

static TABLES: &[TableDecl] = &[
    table("track", "the model's layout"),
    TableDecl {
        selector: Some("beam"),
        noun: "rail",
        ..table("rail", "the rail: a beam on discrete supports")
    },
    TableDecl {
        selector: Some("model"),
        noun: "pad",
        ..table("pad", "the rail pad: its law selected by model")
    },
    TableDecl {
        array: true,
        kinds: &["maxwell"],
        ..table(
            "pad.branch",
            "one Maxwell branch (spring and dashpot in series) of the pad",
        )
    },
    table(
        "pad.temperature",
        "the pad's temperature and the time-temperature shift of its law",
    ),
    TableDecl {
        selector: Some("law"),
        noun: "static curve",
        ..table(
            "pad.preload",
            "the pad's static force-deflection curve and the preload it carries",
        )
    },
    table(
        "sleeper",
        "the sleepers: spacing, mass and (two rails) roll",
    ),
    table("ballast", "the ballast under the sleepers"),
];

static KEYS: &[KeyDecl] = &[
    // [track]
    KeyDecl::new(
        "track",
        "rails",
        "count",
        "number of rails: 1 (one rail on half sleepers) or 2 (both rails on sleepers that bounce and roll)",
    )
    .of(ValueKind::Int)
    .or("1")
    .allow(Allowed::Rule("1 or 2")),
    // [rail]
    KeyDecl::new("rail", "beam", "name", "beam theory of the rail")
        .of(ValueKind::Choice(BEAMS)),
    KeyDecl::new("rail", "youngs_modulus", "Pa", "Young's modulus E of the rail steel")
        .allow(Allowed::Positive)
        .plausible(1.9e11, 2.2e11),
    KeyDecl::new("rail", "second_moment", "m^4", "second moment of area I of the rail section (bending about the horizontal axis)")
        .allow(Allowed::Positive),
    KeyDecl::new("rail", "mass_per_length", "kg/m", "rail mass per unit length")
        .allow(Allowed::Positive),
    KeyDecl::new("rail", "damping_per_length", "N s/m^2", "viscous damping of the rail per unit length")
        .or("0")
        .allow(Allowed::NonNegative),
    KeyDecl::new("rail", "loss_factor", "-", "hysteretic loss factor on E and G (frequency domain only; a run needs 0)")
        .or("0")
        .allow(Allowed::Rule("must be a finite number in [0, 1)")),
    KeyDecl::new("rail", "shear_modulus", "Pa", "shear modulus G of a Timoshenko rail")
        .allow(Allowed::Positive)
        .kinds(&["timoshenko"]),
    KeyDecl::new("rail", "shear_coefficient", "-", "shear coefficient kappa of a Timoshenko rail's section")
        .allow(Allowed::Rule("must be in (0, 1]"))
        .kinds(&["timoshenko"]),
    KeyDecl::new("rail", "area", "m^2", "cross-section area of a Timoshenko rail")
        .allow(Allowed::Positive)
        .kinds(&["timoshenko"]),
    // [pad]
    KeyDecl::new("pad", "model", "name", "the pad's law")
        .of(ValueKind::Choice(PAD_MODELS))
        .or("\"kelvin-voigt\""),
    KeyDecl::new("pad", "stiffness", "N/m", "pad stiffness per rail seat (kelvin-voigt); long-term stiffness k_inf (maxwell)")
        .allow(Allowed::Rule("must be a finite number > 0 [N/m]"))
        .kinds(&["kelvin-voigt", "maxwell"]),
    KeyDecl::new("pad", "damping", "N s/m", "pad viscous damping per rail seat (kelvin-voigt, required); parallel dashpot (maxwell, default 0)")
        .allow(Allowed::Rule("must be a finite number >= 0 [N s/m]"))
        .kinds(&["kelvin-voigt", "maxwell"]),
    KeyDecl::new("pad", "loss_factor", "-", "hysteretic loss factor (kelvin-voigt, default 0); measured loss factors, one per frequency (table)")
        .of(ValueKind::FloatOrList)
        .default(DefaultValue::Value("0"))
        .allow(Allowed::Rule("kelvin-voigt: one number in [0, 1); table: a list, one per frequency"))
        .kinds(&["kelvin-voigt", "table"]),
    KeyDecl::new("pad", "static_stiffness", "N/m", "static (zero-frequency) stiffness of a fractional-zener or table pad")
        .allow(Allowed::Rule("must be a finite number > 0 [N/m]"))
        .kinds(&["fractional-zener", "table"]),
    KeyDecl::new("pad", "high_frequency_stiffness", "N/m", "high-frequency stiffness of a fractional-zener pad")
        .allow(Allowed::Rule("must be a finite number > static_stiffness [N/m]"))
        .kinds(&["fractional-zener"]),
    KeyDecl::new("pad", "relaxation_time", "s", "relaxation time of a fractional-zener pad")
        .allow(Allowed::Rule("must be a finite number > 0 [s]"))
        .kinds(&["fractional-zener"]),
    KeyDecl::new("pad", "order", "-", "fractional order of a fractional-zener pad")
        .allow(Allowed::Rule("in (0, 1]"))
        .kinds(&["fractional-zener"]),
    KeyDecl::new("pad", "frequency", "Hz", "frequencies of a measured (table) pad, ascending")
        .of(ValueKind::FloatList)
        .kinds(&["table"]),
    KeyDecl::new("pad", "storage_stiffness", "N/m", "measured storage stiffness of a table pad, one per frequency")
        .of(ValueKind::FloatList)
        .kinds(&["table"]),
    KeyDecl::new("pad", "fitted_band", "Hz", "the band [lo, hi] where a maxwell or fractional-zener law was fitted (temperature warnings)")
        .of(ValueKind::FloatList)
        .optional()
        .allow(Allowed::Rule("two frequencies [lo, hi] [Hz]"))
        .kinds(&["maxwell", "fractional-zener"]),
    KeyDecl::new("pad", "width", "m", "the pad's length along the rail: its stiffness and damping spread uniformly over [x_s - width/2, x_s + width/2] around each sleeper; 0: a point support")
        .or("0")
        .allow(Allowed::Rule("must be a finite length >= 0, smaller than every sleeper span [m]"))
        .plausible(0.1, 0.25),
    // [[pad.branch]]
    KeyDecl::new("pad.branch", "stiffness", "N/m", "branch stiffness k_i of a Maxwell pad"),
    KeyDecl::new("pad.branch", "relaxation_time", "s", "branch relaxation time tau_i of a Maxwell pad"),
    // [pad.temperature]
    KeyDecl::new("pad.temperature", "value", "degC", "pad temperature"),
    KeyDecl::new("pad.temperature", "reference", "degC", "temperature at which the pad's law was given"),
    KeyDecl::new("pad.temperature", "wlf_c1", "-", "Williams-Landel-Ferry constant C1 (with wlf_c2)")
        .optional(),
    KeyDecl::new("pad.temperature", "wlf_c2", "K", "Williams-Landel-Ferry constant C2 (with wlf_c1)")
        .optional(),
    KeyDecl::new("pad.temperature", "activation_energy", "J/mol", "Arrhenius activation energy (instead of the WLF constants)")
        .optional(),
    // [pad.preload]
    KeyDecl::new("pad.preload", "law", "name", "the static curve's law")
        .of(ValueKind::Choice(PRELOAD_LAWS)),
    KeyDecl::new("pad.preload", "reference", "N", "preload at which the pad's dynamic law was given"),
    KeyDecl::new("pad.preload", "value", "N", "preload the pad carries (frequency domain; --preload overrides)")
        .optional(),
    KeyDecl::new("pad.preload", "tangent_stiffness", "N/m", "unloaded tangent stiffness k0 of the exponential curve k_t = k0 (1 + F / F*)")
        .kinds(&["exponential"]),
    KeyDecl::new("pad.preload", "force_scale", "N", "force scale F* of the exponential curve")
        .kinds(&["exponential"]),
    KeyDecl::new("pad.preload", "coefficient", "N/m^m", "coefficient c of the power curve F = c u^m")
        .kinds(&["power"]),
    KeyDecl::new("pad.preload", "exponent", "-", "exponent m of the power curve F = c u^m")
        .kinds(&["power"]),
    KeyDecl::new("pad.preload", "deflection", "m", "deflections of a measured (table) static curve")
        .of(ValueKind::FloatList)
        .kinds(&["table"]),
    KeyDecl::new("pad.preload", "force", "N", "forces of a measured (table) static curve, one per deflection")
        .of(ValueKind::FloatList)
        .kinds(&["table"]),
    // [sleeper]
    KeyDecl::new("sleeper", "spacing", "m", "sleeper spacing (the track's period); a list: the length of every span, left to right (uneven spacing, runs only)")
        .of(ValueKind::FloatOrList)
        .allow(Allowed::Positive),
    KeyDecl::new("sleeper", "mass", "kg", "mass of the whole sleeper (or mass_per_length with length)")
        .default(DefaultValue::Derived("mass_per_length length"))
        .allow(Allowed::Positive),
    KeyDecl::new("sleeper", "mass_per_length", "kg/m", "sleeper mass per unit length (with length), instead of mass")
        .optional()
        .allow(Allowed::Positive),
    KeyDecl::new("sleeper", "length", "m", "sleeper length l_S")
        .optional()
        .allow(Allowed::Positive),
    KeyDecl::new("sleeper", "rail_seat_distance", "m", "distance l_P between the two rail seats (two rails)")
        .or("1.435")
        .allow(Allowed::Positive),
    KeyDecl::new("sleeper", "roll", "bool", "whether the sleeper rolls (two rails)")
        .of(ValueKind::Bool)
        .or("true"),
    KeyDecl::new("sleeper", "rotational_inertia", "kg m^2", "roll inertia of the sleeper about its centre (two rails)")
        .derived("m l_S^2 / 12")
        .allow(Allowed::Positive),
    // [ballast]
    KeyDecl::new("ballast", "stiffness", "N/m", "ballast stiffness under the whole sleeper (or stiffness_per_length)")
        .derived("stiffness_per_length sleeper.length")
        .allow(Allowed::Positive),
    KeyDecl::new("ballast", "damping", "N s/m", "ballast viscous damping under the whole sleeper (or damping_per_length)")
        .derived("damping_per_length sleeper.length")
        .allow(Allowed::NonNegative),
    KeyDecl::new("ballast", "stiffness_per_length", "N/m^2", "ballast stiffness per unit length of sleeper (with sleeper.length)")
        .optional()
        .allow(Allowed::Positive),
    KeyDecl::new("ballast", "damping_per_length", "N s/m^2", "ballast viscous damping per unit length of sleeper (with sleeper.length)")
        .optional()
        .allow(Allowed::NonNegative),
    KeyDecl::new("ballast", "loss_factor", "-", "hysteretic loss factor of the ballast (frequency domain only; a run needs 0)")
        .or("0")
        .allow(Allowed::Rule("must be a finite number in [0, 1)")),
    KeyDecl::new("ballast", "rotational_stiffness", "N m/rad", "ballast stiffness against the sleeper's roll (two rails)")
        .derived("k l_S^2 / 12")
        .allow(Allowed::Positive),
    KeyDecl::new("ballast", "rotational_damping", "N m s/rad", "ballast damping against the sleeper's roll (two rails)")
        .derived("c l_S^2 / 12")
        .allow(Allowed::NonNegative),
];

/// The track family.
pub static FAMILY: Family = Family {
    name: "track",
    tables: TABLES,
    keys: KEYS,
};

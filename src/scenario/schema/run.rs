//! Declarations of the tables of a time-domain run: `[mesh]`, `[time]`, `[[load]]`, `[output]`.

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

/// The load kinds of `[[load]] kind`.
pub const LOAD_KINDS: &[&str] = &["impulse", "harmonic", "moving"];
/// The pulse shapes of `[[load]] shape`.
pub const PULSE_SHAPES: &[&str] = &["half-sine", "gaussian"];
/// The rails of `[[load]] rail`.
pub const LOAD_RAILS: &[&str] = &["left", "right", "both"];

static TABLES: &[TableDecl] = &[
    table(
        "mesh",
        "the finite track of a run: sleepers, elements, absorbing ends",
    ),
    table(
        "time",
        "time stepping of a run (its presence makes the scenario a run)",
    ),
    TableDecl {
        selector: Some("kind"),
        noun: "load",
        array: true,
        ..table("load", "one load on the rail")
    },
    table("output", "what a run records"),
];

// Plausible ranges (warnings only): time steps 0.1 us-1 ms (a run resolves 10 Hz-20 kHz),
// durations up to 100 s; forces from 1 N (an instrumented hammer) to 2 MN (the P1 force of a
// severe impact is below 1 MN); moving loads 1 kN-1 MN (wheel and axle loads 50-250 kN);
// speeds up to 100 m/s (360 km/h: the fastest service trains run at 350 km/h = 97 m/s; a study
// of the critical speed, above, warns on purpose); positions within 2 km of x = 0.
static KEYS: &[KeyDecl] = &[
    // [mesh]
    KeyDecl::new("mesh", "sleepers", "count", "number of sleepers; x = 0 at the middle one")
        .of(ValueKind::Int)
        .allow(Allowed::Rule("must be an odd number >= 3 (x = 0 is the middle sleeper)")),
    KeyDecl::new("mesh", "elements_per_span", "count", "rail elements between two sleepers")
        .of(ValueKind::Int)
        .allow(Allowed::Rule("must be >= 1 (rail elements between neighbouring sleepers)")),
    KeyDecl::new("mesh", "absorbing_length", "m", "length of each absorbing end zone (0: none)")
        .or("18")
        .plausible(0.0, 5.0e2),
    KeyDecl::new("mesh", "absorbing_mass_damping", "1/s", "peak mass-proportional damping in the absorbing zones")
        .or("2000")
        .plausible(0.0, 1.0e5),
    KeyDecl::new("mesh", "absorbing_stiffness_damping", "s", "peak stiffness-proportional damping in the absorbing zones")
        .or("2e-5")
        .plausible(0.0, 1.0e-2),
    // [time]
    KeyDecl::new("time", "step", "s", "time step (refused below 4 steps per load time scale, warned below 20)")
        .allow(Allowed::Rule("must be a finite number > 0 [s]"))
        .plausible(1.0e-7, 1.0e-3),
    KeyDecl::new("time", "duration", "s", "simulated time")
        .allow(Allowed::Rule("must be a finite number > 0 [s], at least one step"))
        .plausible(1.0e-4, 1.0e2),
    KeyDecl::new("time", "beta", "-", "Newmark beta")
        .or("0.25")
        .allow(Allowed::Rule("2 beta >= gamma >= 1/2")),
    KeyDecl::new("time", "gamma", "-", "Newmark gamma")
        .or("0.5")
        .allow(Allowed::Rule("2 beta >= gamma >= 1/2")),
    KeyDecl::new("time", "start_from_static", "bool", "start from the static deflection under the loads at t = 0 (with vehicles: their static equilibrium)")
        .of(ValueKind::Bool)
        .derived("true with a moving load or vehicles, else false"),
    // [[load]]
    KeyDecl::new("load", "kind", "name", "kind of load").of(ValueKind::Choice(LOAD_KINDS)),
    KeyDecl::new("load", "shape", "name", "pulse shape of an impulse")
        .of(ValueKind::Choice(PULSE_SHAPES))
        .or("\"half-sine\"")
        .kinds(&["impulse"]),
    KeyDecl::new("load", "peak", "N", "peak force of an impulse")
        .allow(Allowed::Finite)
        .kinds(&["impulse"])
        .plausible(1.0, 2.0e6),
    KeyDecl::new("load", "duration", "s", "duration of an impulse")
        .allow(Allowed::Positive)
        .kinds(&["impulse"])
        .plausible(1.0e-5, 1.0),
    KeyDecl::new("load", "at", "m", "position of a stationary (impulse or harmonic) load")
        .allow(Allowed::Finite)
        .kinds(&["impulse", "harmonic"])
        .plausible(-2.0e3, 2.0e3),
    KeyDecl::new("load", "amplitude", "N", "force amplitude of a harmonic load")
        .allow(Allowed::Finite)
        .kinds(&["harmonic"])
        .plausible(1.0, 2.0e6),
    KeyDecl::new("load", "frequency", "Hz", "frequency of a harmonic load (required), or of a moving harmonic load force cos(2 pi f t) (optional)")
        .allow(Allowed::Positive)
        .kinds(&["harmonic", "moving"])
        .plausible(0.1, 2.0e4),
    KeyDecl::new("load", "ramp", "s", "smooth ramp-in time of a harmonic load")
        .derived("5 / frequency")
        .allow(Allowed::NonNegative)
        .kinds(&["harmonic"])
        .plausible(0.0, 1.0e2),
    KeyDecl::new("load", "force", "N", "force of a moving load")
        .allow(Allowed::Finite)
        .kinds(&["moving"])
        .plausible(1.0e3, 1.0e6),
    KeyDecl::new("load", "speed", "m/s", "speed of a moving load")
        .allow(Allowed::Finite)
        .kinds(&["moving"])
        .plausible(0.1, 1.0e2),
    KeyDecl::new("load", "start", "m", "position of a moving load at t = 0")
        .allow(Allowed::Finite)
        .kinds(&["moving"])
        .plausible(-2.0e3, 2.0e3),
    KeyDecl::new("load", "rail", "name", "the rail the load acts on (two rails only; both: the same force on each rail)")
        .of(ValueKind::Choice(LOAD_RAILS))
        .or("\"both\""),
    // [output]
    KeyDecl::new("output", "file", "path", "result file (a relative path is taken from the working directory)")
        .of(ValueKind::Path)
        .derived("the scenario's path with .h5"),
    KeyDecl::new("output", "probes", "m", "probe positions on the rail")
        .of(ValueKind::FloatList)
        .or("[]")
        .plausible(-2.0e3, 2.0e3),
    KeyDecl::new("output", "every", "count", "record every n-th step")
        .of(ValueKind::Int)
        .or("1")
        .allow(Allowed::Rule("must be an integer >= 1 (record every n-th step)")),
    KeyDecl::new("output", "snapshots", "s", "snapshot times, ascending")
        .of(ValueKind::FloatList)
        .or("[]")
        .plausible(0.0, 1.0e2),
    KeyDecl::new("output", "snapshot_interval", "s", "snapshots at 0, interval, 2 interval, ... (instead of snapshots)")
        .optional()
        .plausible(1.0e-6, 1.0e2),
];

/// The run family.
pub static FAMILY: Family = Family {
    name: "run",
    tables: TABLES,
    keys: KEYS,
};

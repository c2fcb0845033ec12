//! Every bad input of the vehicle tables (negative masses or stiffnesses, a vehicle starting
//! outside the track, a wheelbase that does not fit, an irregularity outside the track, a CSV
//! profile that is not sorted or has NaN, an unknown standard, a flat longer than the wheel
//! allows, ...) is one clear error naming the key, exit code 2, and no output file.

mod common;

use common::cli::{self, Outcome};

const RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0

[time]
step = 5.0e-5
duration = 0.01

[[vehicle]]
kind = "car"
body_mass = 16000.0
body_pitch_inertia = 0.985e6
bogie_mass = 1307.5
bogie_pitch_inertia = 738.0
unsprung_mass = 906.5
primary_stiffness = 1.2e6
primary_damping = 4.0e3
secondary_stiffness = 4.3e5
secondary_damping = 2.0e4
bogie_spacing = 4.2
wheelbase = 1.8
speed = 10.0
start = 3.0

[contact]
model = "hertz"
wheel_radius = 0.46

[[irregularity]]
kind = "dipped-joint"
at = 1.0
half_width = 0.5
depth = 3.0e-3

[[wheel_defect]]
kind = "flat"
wheel = 2
length = 0.05
wheel_radius = 0.46

[output]
probes = [0.0]
"#;

/// Runs `trackdyn run` on the track tables plus `run` (with `files` written beside it).
fn run(run: &str, files: &[(&str, &str)]) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let text = format!("{}\n{}", common::track_tables(), run);
    cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("out.h5"))
}

/// Whether the run left its output file or an HDF5 or temporary file beside it.
fn wrote_output(o: &Outcome) -> bool {
    o.out_exists()
        || o.new_files
            .iter()
            .any(|p| p.extension().is_some_and(|x| x == "h5" || x == "tmp"))
}

fn rejected(from: &str, to: &str, needles: &[&str]) {
    rejected_with(from, to, needles, &[]);
}

fn rejected_with(from: &str, to: &str, needles: &[&str], files: &[(&str, &str)]) {
    let o = run(&common::replace(RUN, from, to), files);
    println!("{}", o.stderr);
    o.assert_refused("", needles);
    assert!(!wrote_output(&o), "an output file was written");
    assert_eq!(
        o.stderr.lines().filter(|l| l.starts_with("error")).count(),
        1,
        "{}",
        o.stderr
    );
}

#[test]
fn the_good_vehicle_scenario_runs() {
    let o = run(RUN, &[]);
    assert_eq!(o.code, 0, "{}", o.stderr);
}

#[test]
fn negative_masses_and_stiffnesses_are_refused() {
    rejected(
        "unsprung_mass = 906.5",
        "unsprung_mass = -906.5",
        &["vehicle[0].unsprung_mass", "> 0"],
    );
    rejected(
        "body_mass = 16000.0",
        "body_mass = 0.0",
        &["vehicle[0].body_mass"],
    );
    rejected(
        "primary_stiffness = 1.2e6",
        "primary_stiffness = -1.2e6",
        &["vehicle[0].primary_stiffness"],
    );
    rejected(
        "secondary_damping = 2.0e4",
        "secondary_damping = -2.0e4",
        &["vehicle[0].secondary_damping", ">= 0"],
    );
    rejected(
        "wheel_radius = 0.46\n\n[[irr",
        "wheel_radius = -0.46\n\n[[irr",
        &["contact.wheel_radius"],
    );
}

#[test]
fn a_vehicle_off_the_track_or_leaving_it_is_refused() {
    rejected(
        "start = 3.0",
        "start = 40.0",
        &["vehicle[0].start", "track"],
    );
    rejected(
        "start = 3.0",
        "start = -20.0",
        &["vehicle[0].start", "track"],
    );
    rejected(
        "speed = 10.0",
        "speed = 1000.0",
        &["vehicle[0].speed", "leaves the track"],
    );
    rejected("speed = 10.0", "speed = -10.0", &["vehicle[0].speed"]);
}

#[test]
fn a_wheelbase_that_does_not_fit_is_refused() {
    rejected(
        "wheelbase = 1.8",
        "wheelbase = 4.5",
        &["vehicle[0].wheelbase", "bogie_spacing"],
    );
    rejected(
        "start = 3.0",
        "start = 3.0\ncars = 2\ncar_spacing = 5.0",
        &["vehicle[0].car_spacing"],
    );
}

#[test]
fn an_irregularity_off_the_track_is_refused() {
    rejected(
        "at = 1.0",
        "at = 100.0",
        &["irregularity[0]", "meshed track"],
    );
    rejected(
        "depth = 3.0e-3",
        "depth = -3.0e-3",
        &["irregularity[0].depth"],
    );
}

/// The track tables here have one rail (the default): an irregularity on one side is refused.
#[test]
fn an_irregularity_on_one_rail_of_a_one_rail_track_is_refused() {
    rejected(
        "depth = 3.0e-3",
        "depth = 3.0e-3\nrail = \"left\"",
        &["irregularity[0].rail", "track.rails = 2"],
    );
}

#[test]
fn bad_csv_profiles_are_refused() {
    let profile = "kind = \"profile\"\nfile = \"p.csv\"\n";
    let joint = "kind = \"dipped-joint\"\nat = 1.0\nhalf_width = 0.5\ndepth = 3.0e-3\n";
    rejected_with(
        joint,
        profile,
        &["irregularity[0].file", "increase"],
        &[("p.csv", "x,r\n0.0,0.0\n0.2,1e-5\n0.1,0.0\n")],
    );
    rejected_with(
        joint,
        profile,
        &["irregularity[0].file"],
        &[("p.csv", "x,r\n0.0,0.0\n0.1,NaN\n0.2,0.0\n")],
    );
    rejected_with(joint, profile, &["irregularity[0].file"], &[]);
}

#[test]
fn an_unknown_standard_is_refused() {
    rejected(
        "kind = \"dipped-joint\"\nat = 1.0\nhalf_width = 0.5\ndepth = 3.0e-3\n",
        "kind = \"spectrum\"\nstandard = \"fra-class-7\"\n",
        &["irregularity[0].standard", "iso3095-limit"],
    );
    rejected(
        "kind = \"dipped-joint\"\nat = 1.0\nhalf_width = 0.5\ndepth = 3.0e-3\n",
        "kind = \"spectrum\"\nstandard = \"fra-class-6\"\nshortest_wavelength = 0.01\n",
        &["irregularity[0].shortest_wavelength", "1.5"],
    );
}

#[test]
fn a_flat_that_does_not_fit_the_wheel_is_refused() {
    rejected(
        "length = 0.05",
        "length = 1.0",
        &["wheel_defect[0].length", "diameter"],
    );
    rejected(
        "wheel = 2",
        "wheel = 5",
        &["wheel_defect[0].wheel", "4 wheel"],
    );
}

#[test]
fn keys_of_another_kind_and_stray_tables_are_refused() {
    rejected(
        "start = 3.0",
        "start = 3.0\nstatic_load = 1.0e5",
        &["vehicle[0].static_load", "not a key"],
    );
    let no_vehicle = RUN.split("[[vehicle]]").next().unwrap().to_string()
        + "[[load]]\nkind = \"moving\"\nforce = 1e5\nspeed = 10.0\nstart = 0.0\n\
           [contact]\nmodel = \"linear\"\nstiffness = 1e9\n";
    let o = run(&no_vehicle, &[]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("vehicle"), "{}", o.stderr);
}

/// A vehicle whose last wheel starts in an absorbing zone (the car is 6 m long from first to
/// last wheel, bogie spacing 4.2 m plus wheelbase 1.8 m: start -1.0 puts its wheels at
/// x = -7 .. -1 m, the zone beginning at -6 m) is refused naming the usable interior: the 24 m mesh (41 sleepers,
/// 0.6 m) minus its 6 m absorbing zones is x = -6 .. 6 m, and a start from 0 to 6 m keeps
/// every wheel inside.
#[test]
fn a_vehicle_start_outside_the_usable_interior_names_the_interior() {
    rejected(
        "start = 3.0",
        "start = -1.0",
        &[
            "vehicle[0].start",
            "the usable interior x = -6 .. 6 m",
            "the meshed track x = -12 .. 12 m minus its absorbing zones, 6 m at each end",
            "the wheels stand at x = -7 .. -1 m",
            "a start from 0 to 6 m keeps every wheel inside",
        ],
    );
}

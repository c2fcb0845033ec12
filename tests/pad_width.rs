//! `[pad] width` (issue 21: the pad's length along the rail): the scenario key, its bad
//! inputs (exit code 2, the key named, nothing written), and solvers that do not take a width
//! refuse it instead of ignoring it (the time domain takes it).

mod common;

use common::{cli, replace};

const PAPER: &str = include_str!("../scenarios/paper_table1.toml");

/// Table 1 with `[pad] width = width` (a TOML literal).
fn with_width(width: &str) -> String {
    replace(
        PAPER,
        "damping = 6.3e4              # eta_P [N s/m]\n",
        &format!("damping = 6.3e4\nwidth = {width}\n"),
    )
}

fn assert_rejected(text: &str, args: &[&str], needles: &[&str]) {
    let o = cli::run_out(text, args, "out.file");
    o.assert_refused(&format!("{args:?}: "), needles);
    assert!(o.new_files.is_empty(), "{args:?}: a file was written");
}

const RECEPTANCE: [&str; 7] = ["receptance", "--from", "10", "--to", "20", "--step", "10"];

/// A negative width: exit 2 naming `pad.width`, its value and its line.
#[test]
fn negative_width_is_rejected_naming_pad_width() {
    assert_rejected(
        &with_width("-0.15"),
        &RECEPTANCE,
        &["pad.width", "-0.15", ">= 0", "line 15"],
    );
}

/// A width not smaller than the sleeper spacing (0.6 m): exit 2 naming `pad.width` and the
/// spacing it does not fit.
#[test]
fn width_not_smaller_than_the_spacing_is_rejected() {
    for width in ["0.6", "0.75"] {
        assert_rejected(
            &with_width(width),
            &RECEPTANCE,
            &["pad.width", width, "sleeper.spacing = 0.6 m"],
        );
    }
}

/// The Table 1 track on 41 sleepers with a load standing at the middle sleeper: a run.
const RUN: &str = "[mesh]\nsleepers = 41\nelements_per_span = 4\nabsorbing_length = 6.0\n[time]\n\
                   step = 1.0e-4\nduration = 0.01\n[[load]]\nkind = \"moving\"\nforce = 1.0e5\n\
                   speed = 0.0\nstart = 0.0\n";

/// The time-domain model takes a width (the pad spread over its seat element): `trackdyn
/// static` with `width = 0.15` runs (exit 0) and prints another static state than the point
/// supports'.
#[test]
fn the_time_domain_static_solve_takes_a_width() {
    let seats = cli::run(&format!("{}\n{RUN}", with_width("0.15")), &["static"]);
    assert_eq!(seats.code, 0, "{}", seats.stderr);
    let point = cli::run(&format!("{PAPER}\n{RUN}"), &["static"]);
    assert_eq!(point.code, 0, "{}", point.stderr);
    assert_ne!(seats.stdout, point.stdout);
}

/// A `[sleeper] spacing` list with one span (span 6, 0.3 m) shorter than the width (0.4 m,
/// smaller than the mean spacing): exit 2 naming `pad.width` and the span.
#[test]
fn width_that_does_not_fit_a_span_of_a_spacing_list_is_rejected() {
    let mut spans = vec![0.62; 40];
    spans[5] = 0.3;
    let text = replace(
        &with_width("0.4"),
        "spacing = 0.6 ",
        &format!("spacing = {spans:?} "),
    );
    assert_rejected(
        &format!("{text}\n{RUN}"),
        &["static"],
        &["pad.width", "0.4", "span 6 of sleeper.spacing (0.3 m)"],
    );
}

/// The Floquet commands take a width: `receptance` and `bands` with 0.15 m pads run (exit
/// 0), and the receptance above a sleeper differs from the point support's (the seat carries
/// the rail over its length); `bands` says the pad is spread.
#[test]
fn floquet_commands_take_a_width() {
    let args = [
        "receptance",
        "--from",
        "1000",
        "--to",
        "1500",
        "--step",
        "250",
        "--json",
    ];
    let point = cli::run(PAPER, &args);
    let wide = cli::run(&with_width("0.15"), &args);
    for o in [&point, &wide] {
        assert_eq!(o.code, 0, "{}", o.stderr);
    }
    let magnitude = |o: &cli::Outcome| o.out_json().unwrap().to_string();
    assert_ne!(magnitude(&point), magnitude(&wide));
    let bands = cli::run(&with_width("0.15"), &["bands", "--to", "2000", "--json"]);
    assert_eq!(bands.code, 0, "{}", bands.stderr);
    assert!(
        bands
            .out_json()
            .unwrap()
            .to_string()
            .contains("spread over 0.15 m"),
        "{}",
        bands.stdout
    );
}

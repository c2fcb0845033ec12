//! Cost per Newmark step with a viscoelastic pad (issue 10: within 1.3 x of today's step):
//! the impulse scenario (`scenarios/impulse_above_sleeper.toml`: Table 1 Timoshenko track,
//! 201 sleepers, 10 elements per span, step 2e-5 s) with its Kelvin-Voigt pad (today's step),
//! with the EVA pad of set A (`scenarios/pads/paper_table1_eva_pad.toml`: 4 Maxwell branches per
//! pad), with the fractional-Zener EVA pad (a fitted Prony series over the run's band) and with
//! the studded Kelvin-Voigt pad linearised per pad about its static force under a standing load
//! (its static offsets in every step), one thread, block solver.
//!
//!     cargo bench --bench pads

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;

fn read(relative: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)).unwrap()
}

/// The impulse scenario with its `[pad]` table replaced by the pad tables of `pad_file`
/// (everything of that file from `[pad]` up to `[sleeper]`), or unchanged for `None`.
fn scenario(pad_file: Option<&str>) -> Scenario {
    Scenario::from_str(&scenario_text(pad_file), &scenario_path()).unwrap()
}

fn scenario_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_above_sleeper.toml")
}

/// The text of [`scenario`].
fn scenario_text(pad_file: Option<&str>) -> String {
    let mut text = read("scenarios/impulse_above_sleeper.toml");
    if let Some(file) = pad_file {
        let pads = read(file);
        let pad_tables = &pads[pads.find("\n[pad]").unwrap()..pads.find("\n[sleeper]").unwrap()];
        let start = text.find("\n[pad]").unwrap();
        let end = start + 1 + text[start + 1..].find("\n[").unwrap();
        text = format!("{}{}{}", &text[..start], pad_tables, &text[end..]);
    }
    text
}

/// The studded pad of `scenarios/pads/paper_table1_studded_pad_preload.toml` (Kelvin-Voigt,
/// exponential static curve, 20 kN at rest) under a standing 100 kN from the static state: every
/// pad linearised about its own static force, with its static offset in every step.
fn linearised_studded() -> Scenario {
    let text = scenario_text(Some("scenarios/pads/paper_table1_studded_pad_preload.toml"))
        .replace("start_from_static = false", "start_from_static = true")
        + "\n[[load]]\nkind = \"moving\"\nforce = 1.0e5\nspeed = 0.0\nstart = 0.0\n";
    Scenario::from_str(&text, &scenario_path()).unwrap()
}

fn per_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("pad_step");
    group.throughput(Throughput::Elements(1));
    for (name, file) in [
        ("kelvin_voigt", None),
        (
            "maxwell_eva_set_a",
            Some("scenarios/pads/paper_table1_eva_pad.toml"),
        ),
        (
            "fractional_zener_fitted",
            Some("scenarios/pads/paper_table1_eva_fractional_zener.toml"),
        ),
        ("kelvin_voigt_linearised_per_pad", Some("linearised")),
    ] {
        let s = match file {
            Some("linearised") => linearised_studded(),
            _ => scenario(file),
        };
        let mut simulation = Simulation::new(&s.track, s.run.as_ref().unwrap()).unwrap();
        if file == Some("linearised") {
            assert!(
                simulation.pad_preload().is_some(),
                "the pads are linearised"
            );
        }
        let branches = simulation.model().pad.series().branches.len();
        group.bench_function(format!("{name}/{branches}_branches/201_sleepers"), |b| {
            b.iter(|| {
                if simulation.step_index() >= 20_000 {
                    simulation.reset().unwrap();
                }
                simulation.advance().unwrap();
            })
        });
    }
    group.finish();
}

criterion_group!(benches, per_step);
criterion_main!(benches);

//! The pad laws through the command line: the shipped `scenarios/pads/` files, the temperature
//! and preload studies, `--preload`, the bands note, and every bad pad input (exit code 2, the
//! key named, no output file).

mod common;

use common::cli::{self, Outcome};
use common::replace;

const EVA: &str = include_str!("../scenarios/pads/paper_table1_eva_pad.toml");
const FRACTIONAL: &str = include_str!("../scenarios/pads/paper_table1_eva_fractional_zener.toml");
const TABLE: &str = include_str!("../scenarios/pads/eva_measured_table.toml");
const STUDDED: &str = include_str!("../scenarios/pads/paper_table1_studded_pad_preload.toml");

fn receptance(text: &str) -> Outcome {
    cli::run(
        text,
        &["receptance", "--from", "10", "--to", "100", "--step", "10"],
    )
}

fn assert_rejected(o: &Outcome, needles: &[&str]) {
    o.assert_refused("", needles);
    assert!(!o.out_exists(), "an output file was written");
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
}

/// Every shipped pad scenario runs `receptance` and `bands` (the measured table from 10 Hz).
#[test]
fn shipped_pad_scenarios_run() {
    for text in [EVA, FRACTIONAL, STUDDED] {
        let o = receptance(text);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let o = cli::run(text, &["bands", "--to", "2000"]);
        assert_eq!(o.code, 0, "{}", o.stderr);
    }
    let o = receptance(TABLE);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let o = cli::run(TABLE, &["bands", "--from", "10", "--to", "2000"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
}

/// The bands of a viscoelastic pad say that the storage stiffness is used at each frequency.
#[test]
fn bands_of_a_viscoelastic_pad_say_storage_stiffness() {
    let o = cli::run(EVA, &["bands", "--to", "2000"]);
    assert!(
        o.stdout.contains("storage stiffness Re k*(w)"),
        "{}",
        o.stdout
    );
    let o = cli::run(EVA, &["bands", "--to", "2000", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert!(v["pad"].as_str().unwrap().contains("storage stiffness"));
}

/// A measured pad outside its band: exit 2 naming `pad.frequency` (receptance from 1 Hz,
/// bands from 0 Hz).
#[test]
fn table_pad_outside_its_band_is_a_clear_error() {
    let o = cli::run(
        TABLE,
        &["receptance", "--from", "1", "--to", "100", "--step", "1"],
    );
    assert_rejected(&o, &["`pad.frequency`", "10 to 2982 Hz"]);
    let o = cli::run(TABLE, &["bands", "--to", "2000"]);
    assert_rejected(&o, &["`pad.frequency`"]);
}

/// `pad-study --temperature` on the EVA scenario: the curves, the band edges of
/// `docs/models/pads.md`, and a warning for the temperatures where set A saturates.
#[test]
fn temperature_study_of_the_eva_scenario() {
    let o = cli::run(
        EVA,
        &[
            "pad-study",
            "--temperature",
            "-20,0,20,40",
            "--from",
            "10",
            "--to",
            "1000",
            "--step",
            "10",
            "--json",
        ],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["varied"], "temperature");
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 4);
    let third_at_20 = curves[2]["band_edges_hz"][2].as_f64().unwrap();
    assert!((third_at_20 - 517.4).abs() < 0.05, "{third_at_20}");
    assert_eq!(curves[3]["temperature"], 40.0);
    assert!(
        o.stderr.contains("warning") && o.stderr.contains("glassy"),
        "{}",
        o.stderr
    );
}

/// `pad-study --preload` and `--preload` of the other commands.
#[test]
fn preload_study_and_preload_option() {
    let o = cli::run(
        STUDDED,
        &[
            "pad-study",
            "--preload",
            "0,20e3,80e3",
            "--from",
            "10",
            "--to",
            "600",
            "--step",
            "10",
            "--json",
        ],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["curves"].as_array().unwrap().len(), 3);
    assert_eq!(v["curves"][2]["preload"], 80e3);
    let o = cli::run(
        STUDDED,
        &["bands", "--to", "1000", "--preload", "8e4", "--json"],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    let third = v["band_edges"][2]["frequency_hz"].as_f64().unwrap();
    assert!((third - 814.7).abs() < 0.5, "{third}");
    // A pad without a static curve takes no preload.
    let o = cli::run(EVA, &["bands", "--to", "1000", "--preload", "8e4"]);
    assert_rejected(&o, &["`pad.preload`"]);
}

/// Every bad pad input of issue 10: exit 2, the key named.
#[test]
fn bad_pad_inputs_are_clear_errors() {
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            replace(EVA, "relaxation_time = 2.830e-3", "relaxation_time = 0.0"),
            vec!["`pad.branch[1].relaxation_time`", "> 0", "line"],
        ),
        (
            replace(EVA, "stiffness = 5.374e7", "stiffness = -5.374e7"),
            vec!["`pad.branch[1].stiffness`", ">= 0", "line"],
        ),
        (
            replace(FRACTIONAL, "order = 0.205", "order = 1.5"),
            vec!["`pad.order`", "(0, 1]", "line"],
        ),
        (
            replace(FRACTIONAL, "order = 0.205", "order = 0.0"),
            vec!["`pad.order`", "(0, 1]"],
        ),
        (
            replace(
                TABLE,
                "frequency = [10.0, 100.0, 1000.0, 2982.0]",
                "frequency = [10.0, 1000.0, 100.0, 2982.0]",
            ),
            vec!["`pad.frequency`", "increasing", "line"],
        ),
        (
            replace(
                TABLE,
                "loss_factor = [0.151, 0.155, 0.155, 0.159]",
                "loss_factor = [0.151, -0.155, 0.155, 0.159]",
            ),
            vec!["`pad.loss_factor`", ">= 0", "line"],
        ),
        (
            replace(
                EVA,
                "wlf_c1 = 8.86                # [-]\nwlf_c2 = 101.6               # [K]\n",
                "",
            ),
            vec!["`pad.temperature.wlf_c1`", "shift constants"],
        ),
        (
            replace(
                EVA,
                "value = 20.0                 # pad temperature [C]",
                "value = -90.0",
            ),
            vec!["`pad.temperature.value`", "wlf_c2 + T - T_ref", "line"],
        ),
        (
            replace(STUDDED, "force_scale = 1.0e4          # F* [N]\n", ""),
            vec!["`pad.preload.force_scale`", "exponential"],
        ),
        (
            replace(STUDDED, "law = \"exponential\"", "law = \"power\""),
            vec!["`pad.preload.tangent_stiffness`", "power"],
        ),
        (
            replace(
                EVA,
                "model = \"maxwell\"",
                "model = \"maxwell\"\norder = 0.5",
            ),
            vec!["`pad.order`", "not a key of the maxwell"],
        ),
        (
            replace(EVA, "model = \"maxwell\"", "model = \"burgers\""),
            vec!["burgers", "kelvin-voigt"],
        ),
        (
            replace(
                STUDDED,
                "value = 2.0e4                # static force",
                "value = -2.0e4 #",
            ),
            vec!["`pad.preload.value`", "compression"],
        ),
    ];
    for (text, needles) in &cases {
        assert_rejected(&receptance(text), needles);
    }
    // A temperature outside WLF's range on the command line names the option.
    let o = cli::run(
        EVA,
        &["pad-study", "--temperature", "20,-90", "--step", "100"],
    );
    assert_rejected(&o, &["`--temperature`", "-90"]);
    // A preload study of a pad without a static curve.
    let o = cli::run(EVA, &["pad-study", "--preload", "0,2e4", "--step", "100"]);
    assert_rejected(&o, &["`pad.preload`"]);
    // A stiffness study of a Maxwell pad.
    let o = cli::run(
        EVA,
        &["pad-study", "--pad-stiffness", "1e8", "--step", "100"],
    );
    assert_rejected(&o, &["`--pad-stiffness`", "maxwell"]);
    // Two varied properties at once.
    let o = cli::run(
        STUDDED,
        &[
            "pad-study",
            "--preload",
            "0",
            "--pad-stiffness",
            "1e8",
            "--step",
            "100",
        ],
    );
    assert_rejected(&o, &["one pad property at a time"]);
}

/// A short `trackdyn run` of `text` plus a hammer blow, result file `result.h5` in a temporary
/// directory: the outcome and the file read back when the run wrote it.
fn time_domain_run(text: &str) -> (Outcome, Option<trackdyn::output::hdf5::RunData>) {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{text}\n[mesh]\nsleepers = 41\nelements_per_span = 4\nabsorbing_length = 6.0\n\
         [time]\nstep = 2.0e-5\nduration = 0.01\n[[load]]\nkind = \"impulse\"\n\
         peak = 1.0e4\nduration = 4.0e-4\nat = 0.0\n[output]\nprobes = [0.0]\n"
    );
    let o = cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("result.h5"));
    let data = o
        .out_exists()
        .then(|| trackdyn::output::hdf5::read_run(&dir.path().join("result.h5")).unwrap());
    (o, data)
}

/// Every pad law runs in the time domain; a fitted law's fit error is printed and stored in
/// the result file (root attributes `pad_fit_error_magnitude`, `pad_fit_error_phase_deg`).
#[test]
fn time_domain_runs_report_and_record_the_pad_form() {
    let (o, data) = time_domain_run(FRACTIONAL);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stderr.contains("fit error |k*|"), "{}", o.stderr);
    let data = data.unwrap();
    let (magnitude, phase) = data
        .pad_fit_error
        .expect("a fitted pad records its fit error");
    assert!(magnitude > 0.0 && magnitude < 0.024, "{magnitude}");
    assert!(phase > 0.0 && phase < 1.0, "{phase}");
    assert!(data.pad.contains("fractional-zener"), "{}", data.pad);
    // A Maxwell pad is its own series: no fit error, nothing printed about a fit.
    let (o, data) = time_domain_run(EVA);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(!o.stderr.contains("fit error"), "{}", o.stderr);
    let data = data.unwrap();
    assert_eq!(data.pad_fit_error, None);
    assert!(data.pad.contains("4 Maxwell branches"), "{}", data.pad);
    // A table narrower than the run's band runs with a warning saying where it is fitted.
    let (o, data) = time_domain_run(TABLE);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stderr.contains("warning: the measured pad table covers"),
        "{}",
        o.stderr
    );
    assert!(data.unwrap().pad_fit_error.is_some());
}

/// Bad pad inputs of a time-domain run: exit 2, the key named, no result file.
#[test]
fn bad_time_domain_pad_inputs_are_clear_errors() {
    // A static curve without the static force: the run cannot linearise the pad.
    let text = replace(
        STUDDED,
        "value = 2.0e4                # static force on the pad [N] (--preload overrides)\n",
        "",
    );
    let (o, _) = time_domain_run(&text);
    assert_rejected(&o, &["`pad.preload.value`"]);
    // A branch faster than half the step runs, with a warning naming it.
    let text = replace(
        EVA,
        "relaxation_time = 28.30e-6",
        "relaxation_time = 5.0e-6",
    );
    let (o, _) = time_domain_run(&text);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stderr.contains("pad.branch[3].relaxation_time") && o.stderr.contains("a_i = -0.333"),
        "{}",
        o.stderr
    );
}

//! The user's path through the time domain, end to end with the binary: `trackdyn run` of a
//! shipped impulse scenario, then `trackdyn fft-receptance` of its result file, compared with
//! the Floquet receptance (independent solver) — and `trackdyn validate --quick`.

mod common;

use std::path::Path;
use std::process::Command;

use trackdyn::floquet::Receptance;
use trackdyn::track::Track;

fn trackdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackdyn"))
}

#[test]
fn run_then_fft_receptance_matches_floquet_within_half_a_decibel() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("impulse.h5");
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_above_sleeper.toml");
    let o = trackdyn()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&result)
        .arg("--plot")
        .arg(dir.path().join("plots"))
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(summary.contains("25000 steps"), "{summary}");
    assert!(result.exists());
    // Plots are named after the result file (impulse.h5).
    assert!(dir.path().join("plots/impulse_snapshots_01.png").exists());
    // A second run without --force must not replace the file.
    let again = trackdyn()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&result)
        .arg("--quiet")
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2));

    let o = trackdyn()
        .arg("fft-receptance")
        .arg(&result)
        .args(["--probe", "0", "--to", "2500", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["usable_band_hz"][1].as_f64().unwrap() > 2500.0);
    assert!(v["tail_ratio"].as_f64().unwrap() < 1e-3);
    let f = v["frequency_hz"].as_array().unwrap();
    let re = v["rail"]["re"].as_array().unwrap();
    let im = v["rail"]["im"].as_array().unwrap();
    let track = Track::paper_table1_timoshenko();
    let receptance = Receptance::new(&track.periodic_rail());
    let mut checked = 0;
    for k in (0..f.len()).step_by(25) {
        let freq = f[k].as_f64().unwrap();
        if freq < 30.0 {
            continue;
        }
        let h = trackdyn::C64::new(re[k].as_f64().unwrap(), im[k].as_f64().unwrap());
        let reference = receptance.point(freq, 0.0).unwrap();
        let db = 20.0 * (h.norm() / reference.norm()).log10();
        assert!(db.abs() < 0.5, "{freq} Hz: {db} dB");
        checked += 1;
    }
    assert!(checked > 40);
    // A probe the run does not have is a clear input error.
    let o = trackdyn()
        .arg("fft-receptance")
        .arg(&result)
        .args(["--probe", "0.45"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--probe"));
}

#[test]
fn validate_quick_passes_and_prints_one_table() {
    let o = trackdyn()
        .args(["validate", "--quick", "--no-report"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains(" 0 failed"), "{out}");
    assert!(out.contains("impulse FFT receptance"), "{out}");
    assert!(out.contains("Table 2"), "{out}");
}

/// Issue 7: a 0.2 ms hammer pulse at step 2e-5 s runs; the CLI prints the library's warning on
/// stderr and the result file records it (root attribute `warnings`); a 0.05 ms pulse is
/// refused (exit code 2, no file).
#[test]
fn a_coarse_step_runs_with_a_warning_on_stderr_and_in_the_result_file() {
    let dir = tempfile::tempdir().unwrap();
    let track = common::track_tables();
    let run = |pulse: &str, name: &str| {
        let text = format!(
            "{track}\n[mesh]\nsleepers = 41\nelements_per_span = 4\nabsorbing_length = 6.0\n\
             [time]\nstep = 2.0e-5\nduration = 0.005\n\
             [[load]]\nkind = \"impulse\"\npeak = 1.0e4\nduration = {pulse}\nat = 0.0\n\
             [output]\nprobes = [0.0]\n"
        );
        let out = format!("{name}.h5");
        let o = common::cli::run_in(dir.path(), &text, &["run", "--quiet"], Some(&out));
        (o, dir.path().join(out))
    };
    let (o, result) = run("2.0e-4", "hammer");
    let stderr = &o.stderr;
    assert_eq!(o.code, 0, "{stderr}");
    let printed: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .collect();
    assert_eq!(printed.len(), 1, "{stderr}");
    assert!(
        printed[0].contains("7.0 % at 7500 Hz") && printed[0].contains("up to 2768 Hz"),
        "{stderr}"
    );
    let data = trackdyn::output::hdf5::read_run(&result).unwrap();
    assert_eq!(data.warnings, printed);

    let (o, result) = run("5.0e-5", "too_short");
    assert_eq!(o.code, 2);
    let stderr = &o.stderr;
    assert!(
        stderr.contains("time.step") && stderr.contains("fewer than the 4 needed"),
        "{stderr}"
    );
    assert!(!result.exists());
}

//! Terminal output a person reads (issue 20, item 7): `trackdyn receptance` prints a summary
//! (static stiffness, peaks and anti-resonances with their levels) whose peaks are those of
//! the receptance the same command gives as JSON, and the full table only with `--table`;
//! `decay-rate` explains its columns, with units, in the header. (The validation table's
//! wrapping is tested in `src/output/validation_report.rs`.)

mod common;

use common::cli;
use serde_json::Value;

const PAPER: &str = include_str!("../scenarios/paper_table1.toml");

/// The paper track's rail receptance at midspan, 10-2000 Hz in 2 Hz steps.
const RECEPTANCE: [&str; 9] = [
    "receptance",
    "--from",
    "10",
    "--to",
    "2000",
    "--step",
    "2",
    "--at",
    "midspan",
];

/// The rows (frequency [Hz], level [dB], |H| [m/N], 1/|H| [N/m]) the summary lists under the
/// heading that starts with `heading`.
fn listed(summary: &str, heading: &str) -> Vec<[f64; 4]> {
    summary
        .lines()
        .skip_while(|l| !l.starts_with(heading))
        .skip(2)
        .map_while(|l| {
            let v: Vec<f64> = l.split_whitespace().map_while(|w| w.parse().ok()).collect();
            (v.len() == 4).then(|| [v[0], v[1], v[2], v[3]])
        })
        .collect()
}

fn magnitudes(json: &Value) -> (Vec<f64>, Vec<f64>) {
    let numbers = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let f = numbers(&json["frequency_hz"]);
    let re = numbers(&json["rail"]["re"]);
    let im = numbers(&json["rail"]["im"]);
    let h = re.iter().zip(&im).map(|(a, b)| a.hypot(*b)).collect();
    (f, h)
}

/// The summary's peaks are the local maxima of |H| of the JSON of the same command: the
/// first (the track's resonance on its supports) and the pinned-pinned resonance near
/// 1422 Hz (the paper's Table 2 band edge; at midspan a peak), each within one grid step and
/// at a level between the grid's largest value and 0.5 dB above it (the parabola's vertex).
#[test]
fn receptance_summary_lists_the_first_and_the_pinned_pinned_peaks_of_the_json() {
    let o = cli::run(PAPER, &RECEPTANCE);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let summary = &o.stdout;
    println!("{summary}");
    assert!(summary.lines().count() < 40, "no full table: {summary}");
    assert!(summary.contains("static stiffness "), "{summary}");
    let json = o.out_json().unwrap();
    let (f, h) = magnitudes(&json);
    let grid_peaks: Vec<usize> = (1..h.len() - 1)
        .filter(|&i| h[i] > h[i - 1] && h[i] >= h[i + 1])
        .collect();
    assert!(grid_peaks.len() >= 2, "{grid_peaks:?}");
    let first = grid_peaks[0];
    let pinned = *grid_peaks
        .iter()
        .min_by(|a, b| (f[**a] - 1422.4).abs().total_cmp(&(f[**b] - 1422.4).abs()))
        .unwrap();
    assert!((f[pinned] - 1422.4).abs() < 20.0, "{}", f[pinned]);
    let peaks = listed(summary, "peaks");
    assert_eq!(peaks.len(), grid_peaks.len(), "{summary}");
    for i in [first, pinned] {
        let grid_db = 20.0 * h[i].log10();
        let row = peaks
            .iter()
            .find(|r| (r[0] - f[i]).abs() <= 2.0)
            .unwrap_or_else(|| panic!("no peak near {} Hz in\n{summary}", f[i]));
        println!(
            "grid {} Hz {grid_db:.2} dB; summary {} Hz {} dB",
            f[i], row[0], row[1]
        );
        assert!(
            row[1] >= grid_db - 0.005 && row[1] <= grid_db + 0.5,
            "{row:?} vs {grid_db}"
        );
        // The printed |H| and 1/|H| are the level's.
        assert!(
            (row[2] / 10f64.powf(row[1] / 20.0) - 1.0).abs() < 1e-3,
            "{row:?}"
        );
        assert!((row[3] * row[2] - 1.0).abs() < 1e-3, "{row:?}");
    }
}

/// `--table` adds the full table (a line per frequency) before the summary.
#[test]
fn receptance_table_only_with_the_table_flag() {
    let mut args = RECEPTANCE.to_vec();
    args.push("--table");
    let o = cli::run(PAPER, &args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stdout.lines().count() > 996, "{}", o.stdout);
    assert!(o.stdout.contains("1/|H| [N/m]"));
    assert!(o.stdout.contains("peaks (local maxima"), "{}", o.stdout);
}

/// The decay-rate table's header says what every column is and its unit.
#[test]
fn decay_rate_header_names_its_columns_with_units() {
    let o = cli::run(PAPER, &["decay-rate", "--third-octave"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let header: Vec<&str> = o
        .stdout
        .lines()
        .take_while(|l| !(l.contains("DR [dB/m]") && l.contains("wave [dB/m]")))
        .collect();
    let text = header.join("\n");
    for (column, words) in [
        ("band [Hz]", "one-third-octave band"),
        ("DR [dB/m]", "EN 15461"),
        ("wave [dB/m]", "least attenuated Floquet wave"),
        ("ISO 3095", "[dB/m] lower limit"),
        ("drop [dB]", "farthest position"),
    ] {
        assert!(
            header
                .iter()
                .any(|l| l.trim_start().starts_with(column) && l.contains(words)),
            "{column}: {text}"
        );
    }
}

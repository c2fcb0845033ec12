//! Issue 8, item 4: `trackdyn decay-rate RESULT.h5` on a two-rail run. The hammer test of
//! `scenarios/decay_rate_hammer.toml` on the two-rail Table 1 track with the blow on the
//! RIGHT rail: the rate is the loaded (right) rail's, the document says so (`loaded_rail`),
//! and it agrees with the Floquet rate of the same load processed the same way (the
//! decomposition of `docs/models/two_rails.md`) in every one-third-octave band 100-2500 Hz within
//! the one-rail test's bounds (`tests/cli_decay_rate.rs`: 1 dB/m and 10 %). The same result file's
//! envelope plot titles the ballast force the whole sleeper's (not "per rail").

mod common;

use common::cli;

const HAMMER: &str = include_str!("../scenarios/decay_rate_hammer.toml");

#[test]
fn decay_rate_of_a_two_rail_hammer_run_is_the_loaded_rails() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "[track]\nrails = 2\n\n{}",
        HAMMER.replace(
            "at = 0.3                     # [m]: mid-span",
            "rail = \"right\"\nat = 0.3                     # [m]: mid-span"
        )
    );
    assert!(text.contains("rail = \"right\""));
    std::fs::write(dir.path().join("hammer.toml"), text).unwrap();
    let ran = cli::run_args_in(dir.path(), &["run", "hammer.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let envelopes =
        trackdyn::output::envelope_plot::read_envelopes(&dir.path().join("decay_rate_hammer.h5"))
            .unwrap()
            .expect("a run writes its envelopes");
    assert_eq!(envelopes.rails, 2);
    let figure = trackdyn::output::envelope_plot::envelope_figure(&envelopes);
    let titles: Vec<&str> = figure.panels.iter().map(|p| p.title.as_str()).collect();
    assert!(
        titles
            .iter()
            .any(|t| t.contains("ballast force") && t.contains("(whole sleeper)")),
        "{titles:?}"
    );
    assert!(!titles.iter().any(|t| t.contains("per rail")), "{titles:?}");
    let r = common::hammer_file_third_octave_rate(dir.path());
    assert_eq!(r["loaded_rail"], "right");
    common::assert_hammer_rate_is_floquets(&r);
    let ran = cli::run_args_in(
        dir.path(),
        &["decay-rate", "decay_rate_hammer.h5", "--third-octave"],
    );
    assert_eq!(ran.code, 0);
    let table = &ran.stdout;
    assert!(
        table.contains("the blow on the right rail; the right (loaded) rail's response"),
        "{table}"
    );
}

//! `trackdyn completions` and `trackdyn man` come from the same clap description as `--help`:
//! the completion script of every shell offers every subcommand `--help` lists, `man` writes a
//! page per subcommand and refuses to replace existing pages without `--force`.

use std::process::Command;

fn trackdyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .output()
        .unwrap()
}

/// The subcommands of `trackdyn --help`.
fn subcommands() -> Vec<String> {
    let help = String::from_utf8(trackdyn(&["--help"]).stdout).unwrap();
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|w| w != "help")
        .collect()
}

#[test]
fn completion_scripts_offer_every_subcommand_of_help() {
    let subs = subcommands();
    assert!(subs.len() > 10, "{subs:?}");
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let out = trackdyn(&["completions", shell]);
        assert!(out.status.success(), "{shell}");
        let script = String::from_utf8(out.stdout).unwrap();
        for sub in &subs {
            assert!(
                script.contains(sub.as_str()),
                "{shell} completion lacks {sub}"
            );
        }
    }
    assert_eq!(trackdyn(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn man_writes_a_page_per_subcommand_and_refuses_to_overwrite_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("man1");
    let folder_arg = folder.to_str().unwrap();
    let out = trackdyn(&["man", folder_arg]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for sub in subcommands() {
        let page = folder.join(format!("trackdyn-{sub}.1"));
        let text = std::fs::read_to_string(&page).unwrap_or_else(|_| panic!("no {page:?}"));
        assert!(text.contains(".TH"), "{page:?} is not a roff page");
    }
    assert!(folder.join("trackdyn.1").exists());
    assert!(folder.join("trackdyn-sweep-slurm.1").exists());
    let again = trackdyn(&["man", folder_arg]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert!(trackdyn(&["man", folder_arg, "--force"]).status.success());
}

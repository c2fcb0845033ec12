//! The guide stays true to the program: every relative link and image of `README.md` and the
//! pages under `docs/` resolves (to a file, and to a heading where it names one); every
//! `trackdyn` command line of their code blocks names a real subcommand, flags that
//! subcommand's `--help` lists and scenario files that exist; and the committed key reference
//! `docs/reference/scenario-keys.md` is what `trackdyn keys --markdown` prints
//! (`TRACKDYN_BLESS=1` rewrites it).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The committed key reference, relative to the crate.
const KEYS_PAGE: &str = "docs/reference/scenario-keys.md";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `README.md` and every Markdown page under `docs/`, sorted.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    let mut out = vec![root().join("README.md")];
    walk(&root().join("docs"), &mut out);
    out.sort();
    out
}

/// Lines of a page with their 1-based line numbers.
type NumberedLines = Vec<(usize, String)>;

/// A page's prose lines (outside fenced code blocks, inline code removed) and its code-block
/// lines, each with its 1-based line number.
fn split(text: &str) -> (NumberedLines, NumberedLines) {
    let (mut prose, mut code) = (Vec::new(), Vec::new());
    let mut fenced = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            code.push((i + 1, line.to_string()));
        } else {
            // Inline code spans hold example syntax, not links.
            let mut kept = String::new();
            for (k, part) in line.split('`').enumerate() {
                if k % 2 == 0 {
                    kept.push_str(part);
                }
            }
            prose.push((i + 1, kept));
        }
    }
    (prose, code)
}

/// The targets of the Markdown links and images `[text](target)` / `![alt](target "title")`
/// of a prose line.
fn link_targets(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(open) = rest.find("](") {
        let after = &rest[open + 2..];
        let Some(close) = after.find(')') else { break };
        let target = after[..close].split_whitespace().next().unwrap_or("");
        if !target.is_empty() {
            out.push(target.to_string());
        }
        rest = &after[close..];
    }
    out
}

/// GitHub's anchor of a heading: lower case, spaces to hyphens, punctuation other than `-`
/// and `_` dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a page's headings (outside code blocks), with GitHub's `-1`, `-2` suffixes
/// for repeated ones.
fn anchors(text: &str) -> BTreeSet<String> {
    let (prose, _) = split(text);
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = BTreeSet::new();
    // Headings are taken from the raw line (inline code kept: GitHub keeps its text).
    let raw: Vec<&str> = text.lines().collect();
    for (number, _) in prose {
        let line = raw[number - 1];
        let hashes = line.chars().take_while(|&c| c == '#').count();
        if hashes == 0 || hashes > 6 || !line[hashes..].starts_with(' ') {
            continue;
        }
        let base = slug(&line[hashes..].replace('`', ""));
        let n = seen.entry(base.clone()).or_insert(0);
        out.insert(if *n == 0 {
            base.clone()
        } else {
            format!("{base}-{n}")
        });
        *n += 1;
    }
    out
}

fn relative(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

#[test]
fn every_relative_link_and_image_of_the_guide_resolves() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let (prose, _) = split(&text);
        for (number, line) in prose {
            for target in link_targets(&line) {
                if target.contains("://") || target.starts_with("mailto:") {
                    continue;
                }
                checked += 1;
                let (file, anchor) = match target.split_once('#') {
                    Some((f, a)) => (f, Some(a)),
                    None => (target.as_str(), None),
                };
                let resolved = if file.is_empty() {
                    page.clone()
                } else {
                    page.parent().unwrap().join(file)
                };
                let at = format!("{}:{number}: ({target})", relative(&page));
                if !resolved.exists() {
                    broken.push(format!("{at}: no file {}", relative(&resolved)));
                    continue;
                }
                if let Some(anchor) = anchor {
                    if resolved.extension().is_some_and(|e| e == "md") {
                        let target_text = std::fs::read_to_string(&resolved).unwrap();
                        if !anchors(&target_text).contains(anchor) {
                            broken.push(format!(
                                "{at}: no heading #{anchor} in {}",
                                relative(&resolved)
                            ));
                        }
                    }
                }
            }
        }
    }
    assert!(
        checked > 30,
        "only {checked} links found: is the parser broken?"
    );
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

/// A `trackdyn` command of a code block: the words after `trackdyn` or `cargo run --release --`
/// (a leading `./scripts/setup-debian.sh &&` and a trailing `# comment` removed).
fn command_words(line: &str) -> Option<Vec<String>> {
    let line = line.split(" #").next().unwrap().trim();
    let line = line
        .strip_prefix("./scripts/setup-debian.sh &&")
        .map(str::trim)
        .unwrap_or(line);
    let rest = line
        .strip_prefix("cargo run --release -- ")
        .or_else(|| line.strip_prefix("trackdyn "))?;
    Some(rest.split_whitespace().map(str::to_string).collect())
}

/// The subcommand path of a command's words: `sweep slurm` or one word, when it is one of
/// the binary's subcommands; `None` for prose that starts with "trackdyn".
fn subcommand(words: &[String], known: &BTreeSet<String>) -> Option<Vec<String>> {
    let first = words.first()?;
    if !known.contains(first) {
        return None;
    }
    let mut path = vec![first.clone()];
    if first == "sweep" && words.get(1).is_some_and(|w| w == "slurm") {
        path.push("slurm".into());
    }
    Some(path)
}

/// The `--flags` a subcommand's `--help` lists.
fn flags(path: &[String]) -> BTreeSet<String> {
    help(path)
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .filter_map(|w| w.strip_prefix("--"))
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

fn help(path: &[String]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(path)
        .arg("--help")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "trackdyn {} --help failed",
        path.join(" ")
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The subcommands `trackdyn --help` lists.
fn subcommands() -> BTreeSet<String> {
    let text = help(&[]);
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|w| w != "help")
        .collect()
}

#[test]
fn every_command_of_the_guide_names_real_subcommands_flags_and_files() {
    let known = subcommands();
    assert!(
        known.contains("run") && known.contains("bands"),
        "{known:?}"
    );
    let mut helps: BTreeMap<Vec<String>, BTreeSet<String>> = BTreeMap::new();
    let mut wrong = Vec::new();
    let mut commands = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let (_, code) = split(&text);
        for (number, line) in code {
            let Some(words) = command_words(&line) else {
                continue;
            };
            let Some(path) = subcommand(&words, &known) else {
                continue;
            };
            commands += 1;
            let at = format!("{}:{number}", relative(&page));
            let usage = helps.entry(path.clone()).or_insert_with(|| flags(&path));
            for word in &words[path.len()..] {
                // Usage synopses write optional flags as `[--flag N]`.
                let flag = word.trim_start_matches('[').trim_end_matches(']');
                if let Some(name) = flag.strip_prefix("--") {
                    let name = name.split('=').next().unwrap();
                    if !usage.contains(name) {
                        wrong.push(format!(
                            "{at}: `trackdyn {}` has no flag --{name}",
                            path.join(" ")
                        ));
                    }
                } else if flag.starts_with("scenarios/") && !root().join(flag).exists() {
                    wrong.push(format!("{at}: no scenario file {flag}"));
                }
            }
        }
    }
    assert!(
        commands > 15,
        "only {commands} commands found: is the parser broken?"
    );
    assert!(
        wrong.is_empty(),
        "stale commands in the guide:\n{}",
        wrong.join("\n")
    );
}

/// What the committed key reference must hold: a title, how it is made, the schema's tables.
fn keys_page() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["keys", "--markdown"])
        .output()
        .unwrap();
    assert!(out.status.success());
    format!(
        "# Scenario keys\n\n\
         Every key of a scenario or sweep file: its unit, default, allowed values, plausible \
         range (outside it a run warns) and meaning. This page is generated by \
         `trackdyn keys --markdown` (a test checks that it is current; regenerate it with \
         `TRACKDYN_BLESS=1 cargo test --release --test docs`).\n\n{}",
        String::from_utf8(out.stdout).unwrap()
    )
}

#[test]
fn committed_key_reference_is_what_trackdyn_keys_prints() {
    let page = root().join(KEYS_PAGE);
    let generated = keys_page();
    if std::env::var_os("TRACKDYN_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(page.parent().unwrap()).unwrap();
        std::fs::write(&page, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&page).unwrap_or_default();
    assert!(
        committed == generated,
        "{KEYS_PAGE} is not what `trackdyn keys --markdown` prints (a key was declared or \
         changed?); regenerate it with `TRACKDYN_BLESS=1 cargo test --release --test docs`"
    );
    assert!(generated.contains("`pad.stiffness`"));
}

#[test]
fn link_parser_finds_links_images_and_anchors() {
    assert_eq!(
        link_targets("see [a](x.md#b) and ![i](figures/p.png \"t\") and [c](https://e.org)"),
        vec!["x.md#b", "figures/p.png", "https://e.org"]
    );
    let a = anchors("# Pads and `pad.width`\n```\n# not a heading\n```\n## Pads and pad.width\n");
    assert!(
        a.contains("pads-and-padwidth") && a.contains("pads-and-padwidth-1"),
        "{a:?}"
    );
    assert_eq!(
        command_words("cargo run --release -- run s.toml --plot results   # note").unwrap(),
        vec!["run", "s.toml", "--plot", "results"]
    );
}

//! The validation table (terminal) and report (Markdown).

use crate::validation::cross::ConvergencePoint;
use crate::validation::CheckRow;

/// Markdown table of the convergence study.
pub fn convergence_markdown(points: &[ConvergencePoint]) -> String {
    let mut s = String::from(
        "Impulse above a sleeper, Timoshenko rail, Table 1 damping, 201 sleepers: worst deviation of \
         the rail's FFT receptance from the Floquet receptance over 30-2500 Hz (and the worst \
         magnitude deviation below 1 kHz), for three meshes and two time steps. The time step \
         mostly acts through the trapezoidal rule's frequency warp, `(2/dt) tan(w dt/2)`: 0.8 % \
         at 2.5 kHz for 2e-5 s. The mesh error (a stiffer discrete rail) and the warp (the run \
         responds as the model does at a higher frequency) have opposite signs, so they partly \
         cancel for 10 elements and 2e-5 s; refining both together (20 elements, 1e-5 s) shows \
         the convergence.\n\n",
    );
    s += "| elements per span | time step [s] | worst magnitude [dB] (at Hz) | worst phase [deg] (at Hz) | worst magnitude below 1 kHz [dB] |\n";
    s += "| --- | --- | --- | --- | --- |\n";
    for p in points {
        s += &format!(
            "| {} | {:.0e} | {:+.3} ({:.0}) | {:+.2} ({:.0}) | {:.3} |\n",
            p.elements_per_span,
            p.time_step,
            p.worst_db.0,
            p.worst_db.1,
            p.worst_deg.0,
            p.worst_deg.1,
            p.worst_db_below_1khz
        );
    }
    s
}

/// The table's column headings.
const HEAD: [&str; 6] = [
    "check",
    "expected",
    "computed",
    "deviation",
    "tolerance",
    "result",
];

/// Narrowest `check` column [characters] of a wrapped table: below it the table is stacked
/// (each check on its own lines, its values on an indented line under it).
pub const MIN_NAME_WIDTH: usize = 24;

/// The cells of `rows`, in the order of [`HEAD`].
fn cells(rows: &[CheckRow]) -> Vec<[String; 6]> {
    rows.iter()
        .map(|r| {
            [
                r.name.clone(),
                r.expected.clone(),
                r.computed.clone(),
                r.deviation.clone(),
                r.tolerance.clone(),
                if r.passed { "pass" } else { "FAIL" }.to_string(),
            ]
        })
        .collect()
}

/// `N checks, P passed, F failed`.
fn totals(rows: &[CheckRow]) -> String {
    let failed = rows.iter().filter(|r| !r.passed).count();
    format!(
        "{} checks, {} passed, {} failed\n",
        rows.len(),
        rows.len() - failed,
        failed
    )
}

/// Plain-text table of check rows, columns as wide as their widest entry (the report's
/// width: no line is wrapped).
pub fn table(rows: &[CheckRow]) -> String {
    table_in(rows, usize::MAX)
}

/// [`table`] wrapped to `width` characters (a terminal's): the `check` column takes what the
/// other columns leave and its names wrap at spaces onto continuation lines; when that leaves
/// less than [`MIN_NAME_WIDTH`], each check is stacked instead: its name (wrapped), then its
/// values on an indented line (wrapped). No line is longer than `width` unless one word is
/// (a word is never split).
pub fn table_wrapped(rows: &[CheckRow], width: usize) -> String {
    table_in(rows, width.max(1))
}

fn table_in(rows: &[CheckRow], width: usize) -> String {
    let cells = cells(rows);
    let mut widths = HEAD.map(str::len);
    for row in &cells {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let values: usize = widths[1..].iter().map(|w| w + 2).sum();
    let name_width = widths[0].min(width.saturating_sub(values));
    if name_width < MIN_NAME_WIDTH.min(widths[0]) {
        return stacked(rows, &cells, width);
    }
    let line = |row: &[String]| {
        let name = wrap_words(&row[0], name_width);
        let mut s = format!("{:<w$}", name[0], w = name_width);
        for (c, w) in row.iter().zip(widths).skip(1) {
            s += &format!("  {c:>w$}");
        }
        s.push('\n');
        for more in &name[1..] {
            s += &format!("  {more}\n");
        }
        s
    };
    let mut s = line(&HEAD.map(String::from));
    for row in &cells {
        s += &line(row);
    }
    s + &totals(rows)
}

/// The stacked layout of [`table_wrapped`].
fn stacked(rows: &[CheckRow], cells: &[[String; 6]], width: usize) -> String {
    let mut s = String::new();
    for row in cells {
        for l in wrap_words(&row[0], width) {
            s += &format!("{l}\n");
        }
        let values = format!(
            "{}: {} {}, {} {}, {} {}, {} {}",
            row[5], HEAD[1], row[1], HEAD[2], row[2], HEAD[3], row[3], HEAD[4], row[4]
        );
        for l in wrap_words(&values, width.saturating_sub(4).max(1)) {
            s += &format!("    {l}\n");
        }
    }
    s + &totals(rows)
}

/// `text` in lines of at most `width` characters, broken at spaces (a longer word stands on
/// its own line); the first continuation line is what follows a break, without the space.
/// Always at least one line.
pub fn wrap_words(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut current = String::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        let needed =
            current.chars().count() + usize::from(!current.is_empty()) + word.chars().count();
        if !current.is_empty() && needed > width {
            lines.push(std::mem::take(&mut current));
        }
        if !current.is_empty() {
            current.push(' ');
        }
        current.push_str(word);
    }
    lines.push(current);
    lines
}

/// Markdown report: a summary, the table with notes, extra sections (title, Markdown body),
/// and the plots (caption, path relative to the report).
pub fn markdown(
    title: &str,
    intro: &str,
    rows: &[CheckRow],
    sections: &[(String, String)],
    plots: &[(String, String)],
) -> String {
    let failed = rows.iter().filter(|r| !r.passed).count();
    let mut s = format!("# {title}\n\n{intro}\n\n");
    s += &format!(
        "**{} checks: {} passed, {} failed.**\n\n",
        rows.len(),
        rows.len() - failed,
        failed
    );
    s += "| check | expected | computed | deviation | tolerance | result | note |\n";
    s += "| --- | --- | --- | --- | --- | --- | --- |\n";
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.name,
            r.expected,
            r.computed,
            r.deviation,
            r.tolerance,
            if r.passed { "pass" } else { "**FAIL**" },
            r.note.replace('|', "/")
        );
    }
    for (heading, body) in sections {
        s += &format!("\n## {heading}\n\n{body}\n");
    }
    s += "\n## Figures\n\n";
    for (caption, path) in plots {
        s += &format!("### {caption}\n\n![{caption}]({path})\n\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<CheckRow> {
        let row = |name: &str, passed: bool| CheckRow {
            name: name.into(),
            expected: "1.4224e3 Hz".into(),
            computed: "1.4224e3 Hz".into(),
            deviation: "+3.1e-7 %".into(),
            tolerance: "1e-3 %".into(),
            passed,
            note: "the note is only in the report".into(),
        };
        vec![
            row(
                "Table 2: upper edge of the third passing band (the second pinned-pinned \
                 mode of the rail between sleepers), Timoshenko rail",
                true,
            ),
            row("receptance at 100 Hz", false),
        ]
    }

    /// Every word of `text`, in order.
    fn words(text: &str) -> Vec<&str> {
        text.split_whitespace().collect()
    }

    #[test]
    fn a_wide_terminal_gets_the_whole_table() {
        let r = rows();
        let whole = table(&r);
        let widest = whole.lines().map(|l| l.chars().count()).max().unwrap();
        assert!(widest < 200, "{widest}");
        assert_eq!(table_wrapped(&r, 200), whole);
        assert_eq!(whole.lines().count(), 4, "{whole}");
    }

    #[test]
    fn a_narrow_terminal_wraps_every_line_and_keeps_every_word() {
        let r = rows();
        for width in [60, 100] {
            let text = table_wrapped(&r, width);
            for line in text.lines() {
                assert!(line.chars().count() <= width, "{width}: {line:?}\n{text}");
            }
            // Nothing lost: every check's name, word by word in order, and its values.
            for row in &r {
                let mut hay = words(&text).into_iter();
                for w in words(&row.name) {
                    assert!(hay.any(|h| h == w), "{w} of {}\n{text}", row.name);
                }
                assert!(text.contains(&row.expected) && text.contains(&row.tolerance));
            }
            assert!(text.contains("FAIL") && text.ends_with("2 checks, 1 passed, 1 failed\n"));
        }
        // 60 characters leave no room beside the values: stacked, values indented.
        let narrow = table_wrapped(&r, 60);
        assert!(
            narrow.contains("\n    pass: expected 1.4224e3 Hz"),
            "{narrow}"
        );
        // 100 characters keep the columns, the long name continues under the check column.
        let medium = table_wrapped(&r, 100);
        assert!(medium.starts_with("check "), "{medium}");
        assert!(medium.lines().count() > 4, "{medium}");
    }

    #[test]
    fn words_wrap_at_spaces_and_a_long_word_stands_alone() {
        assert_eq!(wrap_words("a bb ccc dddd", 6), ["a bb", "ccc", "dddd"]);
        assert_eq!(wrap_words("abcdefghij k", 4), ["abcdefghij", "k"]);
        assert_eq!(wrap_words("", 4), [""]);
    }
}

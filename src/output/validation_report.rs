//! The validation table (terminal) and report (Markdown).

use crate::validation::CheckRow;

/// Plain-text table of check rows.
pub fn table(rows: &[CheckRow]) -> String {
    let w = rows.iter().map(|r| r.name.len()).max().unwrap_or(5).max(5);
    let mut s = format!(
        "{:<w$}  {:>26}  {:>14}  {:>12}  {:>9}  {}\n",
        "check", "expected", "computed", "deviation", "tolerance", "result"
    );
    for r in rows {
        s += &format!(
            "{:<w$}  {:>26}  {:>14}  {:>12}  {:>9}  {}\n",
            r.name,
            r.expected,
            r.computed,
            r.deviation,
            r.tolerance,
            if r.passed { "pass" } else { "FAIL" }
        );
    }
    let failed = rows.iter().filter(|r| !r.passed).count();
    s += &format!(
        "{} checks, {} passed, {} failed\n",
        rows.len(),
        rows.len() - failed,
        failed
    );
    s
}

/// Markdown report: a summary, the table with notes, and the plots (paths relative to the
/// report).
pub fn markdown(title: &str, intro: &str, rows: &[CheckRow], plots: &[(String, String)]) -> String {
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
    s += "\n## Figures\n\n";
    for (caption, path) in plots {
        s += &format!("### {caption}\n\n![{caption}]({path})\n\n");
    }
    s
}

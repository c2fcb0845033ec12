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

/// Plain-text table of check rows, columns as wide as their widest entry.
pub fn table(rows: &[CheckRow]) -> String {
    let head = [
        "check",
        "expected",
        "computed",
        "deviation",
        "tolerance",
        "result",
    ];
    let cells: Vec<[String; 6]> = rows
        .iter()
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
        .collect();
    let mut widths = head.map(str::len);
    for row in &cells {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |row: &[String]| {
        let mut s = format!("{:<w$}", row[0], w = widths[0]);
        for (c, w) in row.iter().zip(widths).skip(1) {
            s += &format!("  {c:>w$}");
        }
        s + "\n"
    };
    let mut s = line(&head.map(String::from));
    for row in &cells {
        s += &line(row);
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

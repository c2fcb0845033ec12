//! `trackdyn keys`: the declared schema of scenario and sweep files (every key with its unit,
//! default, allowed values, plausible range and meaning), as text, JSON or Markdown.

use clap::Args;
use trackdyn::scenario::schema::{self, KeyDecl, Schema};

use super::{print_stdout, CliResult};

#[derive(Debug, Args)]
pub struct KeysArgs {
    /// Print a JSON list of { key, unit, default, allowed, plausible, meaning, table }.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print Markdown tables, one per TOML table.
    #[arg(long)]
    pub markdown: bool,
}

/// The meaning of a key, with the kinds of its table it belongs to when not all.
fn meaning(decl: &KeyDecl) -> String {
    if decl.kinds.is_empty() {
        return decl.meaning.to_string();
    }
    let selector = Schema::registered()
        .table(decl.table)
        .and_then(|t| t.selector)
        .unwrap_or("kind");
    let kinds: Vec<String> = decl.kinds.iter().map(|k| format!("\"{k}\"")).collect();
    format!(
        "{} (only {selector} = {})",
        decl.meaning,
        kinds.join(" or ")
    )
}

fn plausible(decl: &KeyDecl) -> String {
    decl.plausible
        .map_or(String::new(), |(lo, hi)| format!("[{lo}, {hi}]"))
}

/// The JSON list of the declarations.
pub fn json() -> serde_json::Value {
    serde_json::Value::Array(
        schema::all()
            .map(|d| {
                serde_json::json!({
                    "key": d.full_key(),
                    "unit": d.unit,
                    "default": d.default.describe(),
                    "allowed": d.allowed_text(),
                    "plausible": d.plausible.map(|(lo, hi)| vec![lo, hi]),
                    "meaning": meaning(d),
                    "table": d.table,
                })
            })
            .collect(),
    )
}

fn markdown() -> String {
    let mut out = String::new();
    let mut table = None;
    for d in schema::all() {
        if table != Some(d.table) {
            table = Some(d.table);
            let decl = Schema::registered().table(d.table);
            let header = match decl {
                Some(t) if t.array => format!("[[{}]]", d.table),
                _ => format!("[{}]", d.table),
            };
            let about = decl.map_or("", |t| t.meaning);
            out.push_str(&format!(
                "\n### `{header}`\n\n{about}\n\n| key | unit | default | allowed | plausible | meaning |\n| --- | --- | --- | --- | --- | --- |\n"
            ));
        }
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            d.full_key(),
            d.unit,
            d.default.describe(),
            d.allowed_text().replace('|', "\\|"),
            plausible(d),
            meaning(d).replace('|', "\\|")
        ));
    }
    out
}

fn text() -> String {
    let mut out = String::new();
    for d in schema::all() {
        out.push_str(&format!(
            "{}  [{}]  default: {}  allowed: {}{}\n    {}\n",
            d.full_key(),
            d.unit,
            d.default.describe(),
            d.allowed_text(),
            if d.plausible.is_some() {
                format!("  plausible: {}", plausible(d))
            } else {
                String::new()
            },
            meaning(d)
        ));
    }
    out
}

pub fn execute(a: KeysArgs) -> CliResult {
    let out = if a.json {
        let mut s = serde_json::to_string_pretty(&json()).unwrap_or_default();
        s.push('\n');
        s
    } else if a.markdown {
        markdown()
    } else {
        text()
    };
    print_stdout(&out);
    Ok(())
}

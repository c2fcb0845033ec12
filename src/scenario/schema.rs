//! The declared schema of scenario and sweep files: one [`KeyDecl`] per key (name, unit,
//! default, allowed range, plausible range, the kinds of its table it belongs to, one-line
//! meaning) and one [`TableDecl`] per table, gathered from the families registered in
//! [`FAMILIES`]; and the [`Reader`] that reads a table of a TOML document against them.
//!
//! Everything about a key is said once, here: the reader checks the value's type and its
//! allowed range, [`Reader::finish`] reports unknown keys and keys of another kind with a
//! message generated from the declarations ("not a key of kind = \"car\"; a car takes speed,
//! start, ..."), and `trackdyn keys` prints the same declarations as the key reference.
//! Every error names the key path as written (`vehicle[0].speed`), the value, what is allowed
//! and the exact line of the key in the file (from the spans of the TOML parser).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use toml::{Table, Value};

use crate::error::{Error, Result};

pub mod run;
pub mod supports;
pub mod sweep;
pub mod track;
pub mod vehicles;

/// The type of a key's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValueKind {
    /// A number (an integer is taken as a number).
    Float,
    /// An integer.
    Int,
    /// `true` or `false`.
    Bool,
    /// A text (a name, a label).
    Text,
    /// A file path (text).
    Path,
    /// One of the listed names.
    Choice(&'static [&'static str]),
    /// One number, or a list of numbers.
    FloatOrList,
    /// A list of numbers.
    FloatList,
    /// A list of integers.
    IntList,
    /// A list of texts.
    TextList,
    /// A value of any type (its table's conversion checks it); the text says what is allowed.
    Any(&'static str),
}

impl ValueKind {
    /// What a value of this kind looks like, for messages and the key reference.
    pub fn describe(&self) -> String {
        match self {
            ValueKind::Float => "a number".into(),
            ValueKind::Int => "an integer".into(),
            ValueKind::Bool => "true or false".into(),
            ValueKind::Text => "a text".into(),
            ValueKind::Path => "a file path".into(),
            ValueKind::Choice(names) => format!("one of {}", quoted_list(names)),
            ValueKind::FloatOrList => "a number or a list of numbers".into(),
            ValueKind::FloatList => "a list of numbers".into(),
            ValueKind::IntList => "a list of integers".into(),
            ValueKind::TextList => "a list of texts".into(),
            ValueKind::Any(what) => (*what).into(),
        }
    }
}

/// The default of a key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultValue {
    /// The key must be given (for the kinds it belongs to).
    Required,
    /// Optional; when absent the feature is off (e.g. no snapshots).
    None,
    /// The literal taken when the key is absent, as written in TOML (`"0"`, `"\"half-sine\""`).
    Value(&'static str),
    /// A default derived from other keys: the formula, e.g. `"m l_S^2 / 12"`.
    Derived(&'static str),
}

impl DefaultValue {
    /// The default as shown in the key reference: `required`, `none`, the literal, or
    /// `derived: formula`.
    pub fn describe(&self) -> String {
        match self {
            DefaultValue::Required => "required".into(),
            DefaultValue::None => "none".into(),
            DefaultValue::Value(v) => (*v).into(),
            DefaultValue::Derived(f) => format!("derived: {f}"),
        }
    }
}

/// The values a key allows (checked by the reader for numbers; the others are described).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Allowed {
    /// Any value of the key's type.
    Any,
    /// A finite number.
    Finite,
    /// A finite number > 0.
    Positive,
    /// A finite number >= 0.
    NonNegative,
    /// A finite number in `[min, max]`.
    Range(f64, f64),
    /// An integer >= the bound.
    IntAtLeast(i64),
    /// A rule the table's conversion checks (it depends on other keys): its text.
    Rule(&'static str),
}

impl Allowed {
    /// The rule as text, with the unit: `"must be a finite number > 0 [Pa]"`.
    pub fn describe(&self, unit: &str) -> String {
        let unit = unit_suffix(unit);
        match self {
            Allowed::Any => "any".into(),
            Allowed::Finite => format!("must be a finite number{unit}"),
            Allowed::Positive => format!("must be a finite number > 0{unit}"),
            Allowed::NonNegative => format!("must be a finite number >= 0{unit}"),
            Allowed::Range(lo, hi) => format!("must be a finite number in [{lo}, {hi}]{unit}"),
            Allowed::IntAtLeast(n) => format!("must be an integer >= {n}"),
            Allowed::Rule(text) => (*text).into(),
        }
    }

    /// Checks a number against the rule (`Any` and `Rule` accept every number).
    fn accepts(&self, v: f64) -> bool {
        match self {
            Allowed::Any | Allowed::Rule(_) => true,
            Allowed::Finite => v.is_finite(),
            Allowed::Positive => v.is_finite() && v > 0.0,
            Allowed::NonNegative => v.is_finite() && v >= 0.0,
            Allowed::Range(lo, hi) => v.is_finite() && v >= *lo && v <= *hi,
            Allowed::IntAtLeast(n) => v >= *n as f64,
        }
    }
}

/// The declaration of one key of one table.
#[derive(Debug, Clone, Copy)]
pub struct KeyDecl {
    /// The table's schema name, without indices: `rail`, `pad.temperature`, `vehicle`,
    /// `zone.ballast`.
    pub table: &'static str,
    /// The key inside its table.
    pub key: &'static str,
    /// The unit: SI (`Pa`, `m`, `N s/m`), `-` for a dimensionless number, `name` for a
    /// choice, `text`, `path`, `bool`, `count`.
    pub unit: &'static str,
    /// The type of the value.
    pub value: ValueKind,
    /// The default.
    pub default: DefaultValue,
    /// What is allowed.
    pub allowed: Allowed,
    /// The plausible range `(low, high)` in the key's unit (for warnings); `None` when not
    /// declared.
    pub plausible: Option<(f64, f64)>,
    /// The values of the table's selector (`kind`, `model`) this key belongs to; empty: all.
    pub kinds: &'static [&'static str],
    /// One-line meaning.
    pub meaning: &'static str,
}

impl KeyDecl {
    /// A required number of `table` with `unit` and `meaning`, allowed any value, for all
    /// kinds: the start of a declaration, refined by the `const` setters below.
    pub const fn new(
        table: &'static str,
        key: &'static str,
        unit: &'static str,
        meaning: &'static str,
    ) -> KeyDecl {
        KeyDecl {
            table,
            key,
            unit,
            value: ValueKind::Float,
            default: DefaultValue::Required,
            allowed: Allowed::Any,
            plausible: None,
            kinds: &[],
            meaning,
        }
    }

    /// With the value type `value`.
    pub const fn of(self, value: ValueKind) -> KeyDecl {
        KeyDecl { value, ..self }
    }

    /// With the default `default`.
    pub const fn default(self, default: DefaultValue) -> KeyDecl {
        KeyDecl { default, ..self }
    }

    /// Optional, with the default literal `literal` (as written in TOML).
    pub const fn or(self, literal: &'static str) -> KeyDecl {
        KeyDecl {
            default: DefaultValue::Value(literal),
            ..self
        }
    }

    /// Optional without a default (absent: the feature is off).
    pub const fn optional(self) -> KeyDecl {
        KeyDecl {
            default: DefaultValue::None,
            ..self
        }
    }

    /// Optional, derived from other keys by `formula` when absent.
    pub const fn derived(self, formula: &'static str) -> KeyDecl {
        KeyDecl {
            default: DefaultValue::Derived(formula),
            ..self
        }
    }

    /// With the allowed values `allowed`.
    pub const fn allow(self, allowed: Allowed) -> KeyDecl {
        KeyDecl { allowed, ..self }
    }

    /// Belonging to the kinds `kinds` of its table only.
    pub const fn kinds(self, kinds: &'static [&'static str]) -> KeyDecl {
        KeyDecl { kinds, ..self }
    }

    /// With the plausible range `(low, high)`.
    pub const fn plausible(self, low: f64, high: f64) -> KeyDecl {
        KeyDecl {
            plausible: Some((low, high)),
            ..self
        }
    }

    /// The full dotted key as sweeps write it (without indices): `pad.temperature.value`.
    pub fn full_key(&self) -> String {
        if self.table.is_empty() {
            self.key.to_string()
        } else {
            format!("{}.{}", self.table, self.key)
        }
    }

    /// Whether the key belongs to the table's kind `kind` (`None`: no kind known).
    pub fn belongs_to(&self, kind: Option<&str>) -> bool {
        match kind {
            None => true,
            Some(k) => self.kinds.is_empty() || self.kinds.contains(&k),
        }
    }

    /// What the key allows, with its type and unit: `"a number, must be a finite number > 0 [Pa]"`.
    pub fn allowed_text(&self) -> String {
        match (self.value, self.allowed) {
            (ValueKind::Choice(_), Allowed::Any) => self.value.describe(),
            (_, Allowed::Any) => format!("{}{}", self.value.describe(), unit_suffix(self.unit)),
            (_, a) => a.describe(self.unit),
        }
    }
}

/// The declaration of one table (or list of tables).
#[derive(Debug, Clone, Copy)]
pub struct TableDecl {
    /// Schema name: `rail`, `pad.temperature`, `vehicle`, `zone.ballast`.
    pub name: &'static str,
    /// The key whose value selects the table's kind (`kind`, `model`, `beam`), if any.
    pub selector: Option<&'static str>,
    /// The noun after the kind in messages: `"pad"` gives "a kelvin-voigt pad takes ...";
    /// empty gives "a car takes ...".
    pub noun: &'static str,
    /// True for a list of tables (`[[load]]`): instances are named `load[0]`, `load[1]`.
    pub array: bool,
    /// The kinds of the parent table this sub-table belongs to; empty: all.
    pub kinds: &'static [&'static str],
    /// One-line meaning.
    pub meaning: &'static str,
}

/// One family of tables (track, run, vehicles, sweep): its tables and their keys.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// Short name (`track`).
    pub name: &'static str,
    /// Its tables.
    pub tables: &'static [TableDecl],
    /// Its keys.
    pub keys: &'static [KeyDecl],
}

/// The registered families: one line per family.
pub static FAMILIES: &[&Family] = &[
    &track::FAMILY,
    &supports::FAMILY,
    &run::FAMILY,
    &vehicles::FAMILY,
    &sweep::FAMILY,
];

/// Every declared key, family by family, in declaration order.
pub fn all() -> impl Iterator<Item = &'static KeyDecl> {
    FAMILIES.iter().flat_map(|f| f.keys.iter())
}

/// Every declared table.
pub fn all_tables() -> impl Iterator<Item = &'static TableDecl> {
    FAMILIES.iter().flat_map(|f| f.tables.iter())
}

/// A registry of declarations: the registered [`FAMILIES`], or another list (tests).
#[derive(Debug, Clone, Copy)]
pub struct Schema {
    families: &'static [&'static Family],
}

impl Schema {
    /// The registered families.
    pub fn registered() -> Schema {
        Schema { families: FAMILIES }
    }

    /// A schema of the given families.
    pub fn of(families: &'static [&'static Family]) -> Schema {
        Schema { families }
    }

    /// The declaration of table `name`.
    pub fn table(&self, name: &str) -> Option<&'static TableDecl> {
        self.families
            .iter()
            .flat_map(|f| f.tables.iter())
            .find(|t| t.name == name)
    }

    /// The keys of table `name`, in declaration order.
    pub fn keys(&self, table: &str) -> Vec<&'static KeyDecl> {
        self.families
            .iter()
            .flat_map(|f| f.keys.iter())
            .filter(|k| k.table == table)
            .collect()
    }

    /// The declaration of `key` in `table`.
    pub fn key(&self, table: &str, key: &str) -> Option<&'static KeyDecl> {
        self.families
            .iter()
            .flat_map(|f| f.keys.iter())
            .find(|k| k.table == table && k.key == key)
    }
}

/// A TOML document with the line of every key, read against a [`Schema`].
#[derive(Debug, Clone)]
pub struct Document {
    path: PathBuf,
    root: Table,
    lines: HashMap<String, usize>,
    schema: Schema,
}

impl Document {
    /// Parses TOML text against the registered schema; `path` names the file in messages.
    /// A TOML syntax error is an [`Error::Parse`] with the parser's line and column.
    pub fn parse(text: &str, path: &Path) -> Result<Document> {
        Self::parse_with(text, path, Schema::registered())
    }

    /// Parses TOML text against `schema`.
    pub fn parse_with(text: &str, path: &Path, schema: Schema) -> Result<Document> {
        // A file named other than `.toml` that fails to parse is most likely not a scenario.
        let prefix = match path.extension().and_then(|e| e.to_str()) {
            Some(e) if !e.eq_ignore_ascii_case("toml") => "not a TOML scenario: ",
            _ => "",
        };
        let parse_error = |e: &toml::de::Error| Error::Parse {
            path: path.to_path_buf(),
            message: super::syntax::syntax_error(text, e, prefix),
        };
        let root: Table = text.parse().map_err(|e| parse_error(&e))?;
        let spanned = toml::de::DeTable::parse(text).map_err(|e| parse_error(&e))?;
        let starts = line_starts(text);
        let mut lines = HashMap::new();
        index_table(spanned.get_ref(), "", &starts, &mut lines);
        Ok(Document {
            path: path.to_path_buf(),
            root,
            lines,
            schema,
        })
    }

    /// The parsed TOML (for key paths that change a document, e.g. sweeps).
    pub fn table(&self) -> &Table {
        &self.root
    }

    /// The file named in messages.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The schema the document is read against.
    pub fn schema(&self) -> Schema {
        self.schema
    }

    /// The 1-based line of a key path as errors write it (`load[0].peak`, `pad.stiffness`,
    /// `output.probes[1]`); a path without an index into a list of tables means its first
    /// table (`load.peak` is `load[0].peak`).
    pub fn line(&self, key_path: &str) -> Option<usize> {
        if let Some(&l) = self.lines.get(key_path) {
            return Some(l);
        }
        // `load.peak` -> `load[0].peak`: index the first list of tables on the way.
        let mut walked = String::new();
        for (n, part) in key_path.split('.').enumerate() {
            if n > 0 {
                walked.push('.');
            }
            walked.push_str(part);
            if !part.contains('[') && self.lines.contains_key(&format!("{walked}[0]")) {
                walked.push_str("[0]");
            }
        }
        self.lines.get(&walked).copied()
    }

    /// Adds the line of its key to an [`Error::InvalidParameter`] that has none.
    pub fn locate(&self, error: Error) -> Error {
        error.with_line(|key| self.line(key))
    }

    /// The reader of the top level of the document (schema table `""`: its keys are the
    /// top-level tables).
    pub fn root(&self) -> Reader<'_> {
        Reader {
            doc: self,
            table: String::new(),
            path: String::new(),
            values: &self.root,
            kind: None,
            parent_kind: None,
        }
    }
}

/// One table instance of a [`Document`] (e.g. `vehicle[0]`) and the declarations of its
/// schema table: typed values with the declared checks, errors with key path and line, and
/// [`Reader::finish`] for unknown keys and keys of another kind.
#[derive(Debug, Clone)]
pub struct Reader<'a> {
    doc: &'a Document,
    table: String,
    path: String,
    values: &'a Table,
    kind: Option<String>,
    parent_kind: Option<String>,
}

impl<'a> Reader<'a> {
    /// The schema name of the table (`vehicle`).
    pub fn table_name(&self) -> &str {
        &self.table
    }

    /// The instance path (`vehicle[0]`; empty for the top level).
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The TOML values of the table.
    pub fn values(&self) -> &'a Table {
        self.values
    }

    /// The document.
    pub fn document(&self) -> &'a Document {
        self.doc
    }

    /// The key path of `key` in this instance: `vehicle[0].speed`.
    pub fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{}", self.path, key)
        }
    }

    /// The line of `key` in the file, if it is given.
    pub fn line(&self, key: &str) -> Option<usize> {
        self.doc.lines.get(&self.key_path(key)).copied()
    }

    /// The line of this table's header (or of its first key), if known.
    pub fn table_line(&self) -> Option<usize> {
        self.doc
            .lines
            .get(&self.path)
            .copied()
            .or_else(|| self.values.keys().filter_map(|k| self.line(k)).min())
    }

    /// Whether `key` is given.
    pub fn has(&self, key: &str) -> bool {
        self.values.contains_key(key)
    }

    /// The raw TOML value of `key`, if given.
    pub fn raw(&self, key: &str) -> Option<&'a Value> {
        self.values.get(key)
    }

    /// Sets the kind of the instance (the value of its selector), used by the kind checks of
    /// [`Reader::finish`] and the messages. Without it, the selector's value is used.
    pub fn set_kind(&mut self, kind: &str) {
        self.kind = Some(kind.to_string());
    }

    /// The kind of the instance: set by [`Reader::set_kind`], else the selector's text value.
    pub fn kind(&self) -> Option<String> {
        if let Some(k) = &self.kind {
            return Some(k.clone());
        }
        let selector = self.decl_table()?.selector?;
        match self.values.get(selector) {
            Some(Value::String(s)) => Some(s.clone()),
            _ => None,
        }
    }

    /// An [`Error::InvalidParameter`] for `key` of this table, with its line.
    pub fn invalid(&self, key: &str, value: impl std::fmt::Display, allowed: &str) -> Error {
        Error::InvalidParameter {
            key: self.key_path(key),
            value: value.to_string(),
            allowed: allowed.to_string(),
            line: self.line(key),
        }
    }

    /// An [`Error::MissingParameter`] for `key` of this table: `allowed` says what to give.
    pub fn missing(&self, key: &str, allowed: &str) -> Error {
        Error::MissingParameter {
            key: self.key_path(key),
            allowed: allowed.to_string(),
        }
    }

    /// Prefixes the key of a domain error (named by the domain's field, `youngs_modulus`)
    /// with this instance's path (`rail.youngs_modulus`) and adds its line.
    pub fn within(&self, error: Error) -> Error {
        match error {
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line,
            } => {
                let line = line.or_else(|| self.line(&key));
                Error::InvalidParameter {
                    key: self.key_path(&key),
                    value,
                    allowed,
                    line,
                }
            }
            Error::MissingParameter { key, allowed } => Error::MissingParameter {
                key: self.key_path(&key),
                allowed,
            },
            other => other,
        }
    }

    fn decl_table(&self) -> Option<&'static TableDecl> {
        self.doc.schema.table(&self.table)
    }

    /// The declaration of `key`; an undeclared key is a bug of the caller, reported as an
    /// error naming the key (never a panic).
    pub fn decl(&self, key: &str) -> Result<&'static KeyDecl> {
        self.doc.schema.key(&self.table, key).ok_or_else(|| {
            Error::Numerical(format!(
                "internal: key `{key}` of table [{}] is not declared in the schema",
                self.table
            ))
        })
    }

    fn wrong_type(&self, key: &str, value: &Value, decl: &KeyDecl) -> Error {
        self.invalid(
            key,
            show(value),
            &format!(
                "invalid type: {} given, expected {}{}",
                value.type_str(),
                decl.value.describe(),
                unit_suffix(decl.unit)
            ),
        )
    }

    fn number(&self, key: &str, value: &Value, decl: &KeyDecl) -> Result<f64> {
        match value {
            Value::Float(v) => Ok(*v),
            Value::Integer(i) => Ok(*i as f64),
            other => Err(self.wrong_type(key, other, decl)),
        }
    }

    fn check_number(&self, key: &str, shown_key: &str, v: f64, decl: &KeyDecl) -> Result<f64> {
        if decl.allowed.accepts(v) {
            Ok(v)
        } else {
            Err(Error::InvalidParameter {
                key: self.key_path(shown_key),
                value: v.to_string(),
                allowed: decl.allowed.describe(decl.unit),
                line: self.line(shown_key).or_else(|| self.line(key)),
            })
        }
    }

    /// A number (`Float`, or one number of a `FloatOrList`), checked against its allowed
    /// range; `None` when absent.
    pub fn f64(&self, key: &str) -> Result<Option<f64>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(v) => {
                let x = self.number(key, v, decl)?;
                self.check_number(key, key, x, decl).map(Some)
            }
        }
    }

    /// A number that must be given: a missing key is an [`Error::MissingParameter`] saying
    /// what to give.
    pub fn required_f64(&self, key: &str) -> Result<f64> {
        self.f64(key)?.ok_or_else(|| self.missing_required(key))
    }

    /// The error of a missing required key, generated from its declaration.
    pub fn missing_required(&self, key: &str) -> Error {
        match self.doc.schema.key(&self.table, key) {
            Some(decl) => {
                let at = match self.table_line() {
                    Some(l) if !self.path.is_empty() => format!(" ([{}] at line {l})", self.path),
                    _ if !self.path.is_empty() => format!(" ([{}])", self.path),
                    _ => String::new(),
                };
                let kind = self
                    .kind()
                    .filter(|_| !decl.kinds.is_empty())
                    .map(|k| format!("{} needs ", self.kind_phrase(&k)))
                    .unwrap_or_default();
                Error::MissingParameter {
                    key: self.key_path(key),
                    allowed: format!(
                        "missing field `{key}`{at}: {kind}{}{} ({})",
                        decl.meaning,
                        unit_suffix(decl.unit),
                        decl.allowed_text()
                    ),
                }
            }
            None => self.missing(key, "a required key"),
        }
    }

    /// An integer, checked against its allowed range; `None` when absent.
    pub fn i64(&self, key: &str) -> Result<Option<i64>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Integer(i)) => {
                if decl.allowed.accepts(*i as f64) {
                    Ok(Some(*i))
                } else {
                    Err(self.invalid(key, i, &decl.allowed.describe(decl.unit)))
                }
            }
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    /// An integer that must be given.
    pub fn required_i64(&self, key: &str) -> Result<i64> {
        self.i64(key)?.ok_or_else(|| self.missing_required(key))
    }

    /// `true` or `false`; `None` when absent.
    pub fn bool(&self, key: &str) -> Result<Option<bool>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Boolean(b)) => Ok(Some(*b)),
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    /// A text (`Text`, `Path`); `None` when absent.
    pub fn text(&self, key: &str) -> Result<Option<&'a str>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    /// A text that must be given.
    pub fn required_text(&self, key: &str) -> Result<&'a str> {
        self.text(key)?.ok_or_else(|| self.missing_required(key))
    }

    /// One of the names of a `Choice` declaration, as the declared `&'static str` (match it
    /// to the domain enum); an unknown name is an error listing the names; `None` when absent.
    pub fn choice(&self, key: &str) -> Result<Option<&'static str>> {
        let decl = self.decl(key)?;
        let names: &'static [&'static str] = match decl.value {
            ValueKind::Choice(names) => names,
            _ => &[],
        };
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => match names.iter().find(|n| **n == s.as_str()) {
                Some(n) => Ok(Some(n)),
                None => Err(self.invalid(
                    key,
                    format!("\"{s}\""),
                    &format!(
                        "unknown variant `{s}`, expected {}",
                        or_list(&names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>())
                    ),
                )),
            },
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    /// A choice that must be given.
    pub fn required_choice(&self, key: &str) -> Result<&'static str> {
        self.choice(key)?.ok_or_else(|| self.missing_required(key))
    }

    /// A list of numbers, each checked against the allowed range (an error names the entry,
    /// `output.probes[1]`); `None` when absent.
    pub fn f64_list(&self, key: &str) -> Result<Option<Vec<f64>>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Array(items)) => self.numbers(key, items, decl).map(Some),
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    fn numbers(&self, key: &str, items: &[Value], decl: &KeyDecl) -> Result<Vec<f64>> {
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let entry = format!("{key}[{i}]");
                let x = match item {
                    Value::Float(v) => *v,
                    Value::Integer(n) => *n as f64,
                    other => return Err(self.wrong_type(&entry, other, decl)),
                };
                self.check_number(key, &entry, x, decl)
            })
            .collect()
    }

    /// One number or a list of numbers (`FloatOrList`), each checked; `None` when absent.
    pub fn f64_or_list(&self, key: &str) -> Result<Option<FloatOrList>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Array(items)) => {
                Ok(Some(FloatOrList::List(self.numbers(key, items, decl)?)))
            }
            Some(v) => {
                let x = self.number(key, v, decl)?;
                Ok(Some(FloatOrList::One(
                    self.check_number(key, key, x, decl)?,
                )))
            }
        }
    }

    /// A list of integers (each checked against the allowed range); `None` when absent.
    pub fn i64_list(&self, key: &str) -> Result<Option<Vec<i64>>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, item)| {
                    let entry = format!("{key}[{i}]");
                    match item {
                        Value::Integer(n) if decl.allowed.accepts(*n as f64) => Ok(*n),
                        Value::Integer(n) => {
                            Err(self.invalid(&entry, n, &decl.allowed.describe(decl.unit)))
                        }
                        other => Err(self.wrong_type(&entry, other, decl)),
                    }
                })
                .collect::<Result<Vec<_>>>()
                .map(Some),
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    /// A list of texts; `None` when absent.
    pub fn text_list(&self, key: &str) -> Result<Option<Vec<&'a str>>> {
        let decl = self.decl(key)?;
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, item)| match item {
                    Value::String(s) => Ok(s.as_str()),
                    other => Err(self.wrong_type(&format!("{key}[{i}]"), other, decl)),
                })
                .collect::<Result<Vec<_>>>()
                .map(Some),
            Some(other) => Err(self.wrong_type(key, other, decl)),
        }
    }

    fn sub_name(&self, key: &str) -> String {
        if self.table.is_empty() {
            key.to_string()
        } else {
            format!("{}.{}", self.table, key)
        }
    }

    fn child(&self, key: &str, path: String, values: &'a Table) -> Reader<'a> {
        Reader {
            doc: self.doc,
            table: self.sub_name(key),
            path,
            values,
            kind: None,
            parent_kind: self.kind(),
        }
    }

    /// The reader of sub-table `key` (`[pad.temperature]`, the dotted keys `ballast.stiffness`
    /// of a `[[zone]]`); `None` when absent. A value that is not a table is an error.
    pub fn table(&self, key: &str) -> Result<Option<Reader<'a>>> {
        match self.values.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(self.child(key, self.key_path(key), t))),
            Some(other) => Err(self.invalid(
                key,
                show(other),
                &format!("invalid type: {} given, expected a table", other.type_str()),
            )),
        }
    }

    /// The readers of the list of tables `key` (`[[load]]`), named `load[0]`, `load[1]`;
    /// empty when absent.
    pub fn tables(&self, key: &str) -> Result<Vec<Reader<'a>>> {
        match self.values.get(key) {
            None => Ok(Vec::new()),
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, item)| match item {
                    Value::Table(t) => {
                        Ok(self.child(key, format!("{}[{i}]", self.key_path(key)), t))
                    }
                    other => Err(self.invalid(
                        &format!("{key}[{i}]"),
                        show(other),
                        &format!("invalid type: {} given, expected a table", other.type_str()),
                    )),
                })
                .collect(),
            Some(other) => Err(self.invalid(
                key,
                show(other),
                &format!(
                    "invalid type: {} given, expected a list of tables ([[{key}]])",
                    other.type_str()
                ),
            )),
        }
    }

    /// "car", "impulse load", "kelvin-voigt pad": the kind with its table's noun.
    fn kind_noun(&self, kind: &str) -> String {
        let noun = self.decl_table().map(|t| t.noun).unwrap_or("");
        if noun.is_empty() {
            kind.to_string()
        } else {
            format!("{kind} {noun}")
        }
    }

    /// "a car", "an impulse load", "a kelvin-voigt pad": the kind with its table's noun.
    fn kind_phrase(&self, kind: &str) -> String {
        let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {}", self.kind_noun(kind))
    }

    /// The names this instance takes (its keys of its kind, then its sub-tables), as in
    /// "a car takes speed, start, ...".
    pub fn takes(&self) -> String {
        let kind = self.kind();
        let selector = self.decl_table().and_then(|t| t.selector);
        let mut names: Vec<&str> = self
            .doc
            .schema
            .keys(&self.table)
            .into_iter()
            .filter(|d| d.belongs_to(kind.as_deref()) && Some(d.key) != selector)
            .map(|d| d.key)
            .collect();
        for t in self.sub_tables() {
            if t.kinds.is_empty() || kind.as_deref().map_or(true, |k| t.kinds.contains(&k)) {
                names.push(&t.name[t.name.rfind('.').map_or(0, |i| i + 1)..]);
            }
        }
        let who = match (&kind, selector) {
            (Some(k), Some(_)) => self.kind_phrase(k),
            _ if self.table.is_empty() => "a scenario".to_string(),
            _ => format!("[{}]", self.table),
        };
        format!("{who} takes {}", names.join(", "))
    }

    fn sub_tables(&self) -> Vec<&'static TableDecl> {
        let prefix = if self.table.is_empty() {
            String::new()
        } else {
            format!("{}.", self.table)
        };
        self.doc
            .schema
            .families
            .iter()
            .flat_map(|f| f.tables.iter())
            .filter(|t| {
                t.name.len() > prefix.len()
                    && t.name.starts_with(&prefix)
                    && !t.name[prefix.len()..].contains('.')
            })
            .collect()
    }

    /// Checks every key given in the table: a key the schema does not declare for this table
    /// is an "unknown field" error (an [`Error::Parse`] with its line and what the table
    /// takes); a key of another kind is an [`Error::InvalidParameter`] "not a key of kind =
    /// \"car\"; a car takes ...". Sub-tables are checked by their own readers.
    pub fn finish(&self) -> Result<()> {
        self.finish_except(&[])
    }

    /// [`Reader::finish`], accepting the keys `read_elsewhere` without a declaration (tables
    /// still read by another parser).
    pub fn finish_except(&self, read_elsewhere: &[&str]) -> Result<()> {
        let kind = self.kind();
        let table = self.decl_table();
        let selector = table.and_then(|t| t.selector);
        let subs = self.sub_tables();
        for key in self.values.keys() {
            let leaf = key.as_str();
            if read_elsewhere.contains(&leaf) {
                continue;
            }
            if let Some(decl) = self.doc.schema.key(&self.table, leaf) {
                if !decl.belongs_to(kind.as_deref()) {
                    let kind = kind.as_deref().unwrap_or("");
                    return Err(self.invalid(
                        leaf,
                        given(&self.values[leaf]),
                        &format!(
                            "not a key of the {} ({} = \"{kind}\"); {}",
                            self.kind_noun(kind),
                            selector.unwrap_or("kind"),
                            self.takes()
                        ),
                    ));
                }
                continue;
            }
            let sub = subs
                .iter()
                .find(|t| t.name[t.name.rfind('.').map_or(0, |i| i + 1)..] == *leaf);
            match sub {
                Some(t) => {
                    if !(t.kinds.is_empty()
                        || kind.as_deref().map_or(true, |k| t.kinds.contains(&k)))
                    {
                        let kind = kind.as_deref().unwrap_or("");
                        return Err(self.invalid(
                            leaf,
                            given(&self.values[leaf]),
                            &format!(
                                "not a table of the {} ({} = \"{kind}\"); {}",
                                self.kind_noun(kind),
                                selector.unwrap_or("kind"),
                                self.takes()
                            ),
                        ));
                    }
                }
                None => {
                    let at = self
                        .line(leaf)
                        .map(|l| format!(" at line {l}"))
                        .unwrap_or_default();
                    let of = if self.path.is_empty() {
                        "the file".to_string()
                    } else {
                        format!("[{}]", self.path)
                    };
                    return Err(Error::Parse {
                        path: self.doc.path.clone(),
                        message: format!("unknown field `{leaf}` in {of}{at}: {}", self.takes()),
                    });
                }
            }
        }
        Ok(())
    }

    /// The kind of the parent instance (for a sub-table), if known.
    pub fn parent_kind(&self) -> Option<&str> {
        self.parent_kind.as_deref()
    }
}

/// One number or a list of numbers.
#[derive(Debug, Clone, PartialEq)]
pub enum FloatOrList {
    /// One number.
    One(f64),
    /// A list.
    List(Vec<f64>),
}

fn unit_suffix(unit: &str) -> String {
    match unit {
        "" | "name" | "text" | "path" | "bool" | "count" => String::new(),
        u => format!(" [{u}]"),
    }
}

fn quoted_list(names: &[&str]) -> String {
    or_list(&names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>())
}

fn or_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// A given value for messages: as written, or `(a table)`, `(2 tables)`.
fn given(value: &Value) -> String {
    match value {
        Value::Table(_) => "(a table)".into(),
        Value::Array(items) if items.iter().all(Value::is_table) && !items.is_empty() => {
            format!("({} tables)", items.len())
        }
        other => show(other),
    }
}

/// A TOML value as written (strings quoted, tables and lists in inline form).
fn show(value: &Value) -> String {
    match value {
        Value::String(s) => format!("\"{s}\""),
        other => other.to_string(),
    }
}

fn line_starts(text: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

fn line_of(starts: &[usize], offset: usize) -> usize {
    starts.partition_point(|&s| s <= offset)
}

fn index_table(
    table: &toml::de::DeTable<'_>,
    prefix: &str,
    starts: &[usize],
    lines: &mut HashMap<String, usize>,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        lines
            .entry(path.clone())
            .or_insert(line_of(starts, key.span().start));
        index_value(value, &path, starts, lines);
    }
}

fn index_value(
    value: &toml::Spanned<toml::de::DeValue<'_>>,
    path: &str,
    starts: &[usize],
    lines: &mut HashMap<String, usize>,
) {
    match value.get_ref() {
        toml::de::DeValue::Table(t) => index_table(t, path, starts, lines),
        toml::de::DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let p = format!("{path}[{i}]");
                lines.insert(p.clone(), line_of(starts, item.span().start));
                index_value(item, &p, starts, lines);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static TABLES: &[TableDecl] = &[
        TableDecl {
            name: "wagon",
            selector: Some("kind"),
            noun: "",
            array: true,
            kinds: &[],
            meaning: "a test vehicle",
        },
        TableDecl {
            name: "wagon.brake",
            selector: None,
            noun: "",
            array: false,
            kinds: &["car"],
            meaning: "a test sub-table",
        },
        TableDecl {
            name: "plate",
            selector: None,
            noun: "",
            array: false,
            kinds: &[],
            meaning: "a table without kinds",
        },
    ];

    const fn key(
        table: &'static str,
        key: &'static str,
        kinds: &'static [&'static str],
    ) -> KeyDecl {
        KeyDecl {
            table,
            key,
            unit: "m/s",
            value: ValueKind::Float,
            default: DefaultValue::Required,
            allowed: Allowed::Positive,
            plausible: None,
            kinds,
            meaning: "test speed",
        }
    }

    static KEYS: &[KeyDecl] = &[
        KeyDecl {
            value: ValueKind::Choice(&["wheel", "car"]),
            unit: "name",
            allowed: Allowed::Any,
            ..key("wagon", "kind", &[])
        },
        key("wagon", "speed", &[]),
        key("wagon", "body_mass", &["car"]),
        KeyDecl {
            value: ValueKind::FloatList,
            allowed: Allowed::Finite,
            unit: "m",
            ..key("wagon", "probes", &["wheel"])
        },
        key("wagon.brake", "force", &[]),
        KeyDecl {
            value: ValueKind::Int,
            unit: "count",
            allowed: Allowed::IntAtLeast(3),
            ..key("plate", "count", &[])
        },
    ];

    static FAMILY: Family = Family {
        name: "test",
        tables: TABLES,
        keys: KEYS,
    };
    static TEST: &[&Family] = &[&FAMILY];

    fn doc(text: &str) -> Document {
        Document::parse_with(text, Path::new("t.toml"), Schema::of(TEST)).unwrap()
    }

    const TEXT: &str = "[plate]\ncount = 5\n\n[[wagon]]\nkind = \"wheel\"\nspeed = 20.0\nprobes = [0.0, 1]\n\n[[wagon]]\nkind = \"car\"\nspeed = 30\nbody_mass = 4.0e4\n[wagon.brake]\nforce = 2.0\n";

    #[test]
    fn reads_typed_values_of_tables_and_lists_of_tables() {
        let d = doc(TEXT);
        let root = d.root();
        root.finish().unwrap();
        let plate = root.table("plate").unwrap().unwrap();
        assert_eq!(plate.required_i64("count").unwrap(), 5);
        plate.finish().unwrap();
        let wagons = root.tables("wagon").unwrap();
        assert_eq!(wagons.len(), 2);
        assert_eq!(wagons[0].path(), "wagon[0]");
        assert_eq!(wagons[0].required_choice("kind").unwrap(), "wheel");
        assert_eq!(wagons[0].f64_list("probes").unwrap(), Some(vec![0.0, 1.0]));
        // An integer is taken as a number.
        assert_eq!(wagons[1].required_f64("speed").unwrap(), 30.0);
        assert_eq!(wagons[1].f64("body_mass").unwrap(), Some(4.0e4));
        let brake = wagons[1].table("brake").unwrap().unwrap();
        assert_eq!(brake.path(), "wagon[1].brake");
        assert_eq!(brake.required_f64("force").unwrap(), 2.0);
        for w in &wagons {
            w.finish().unwrap();
        }
    }

    #[test]
    fn lines_are_those_of_the_keys_in_the_file() {
        let d = doc(TEXT);
        // Expected lines counted in TEXT.
        assert_eq!(d.line("plate.count"), Some(2));
        assert_eq!(d.line("wagon[0].speed"), Some(6));
        assert_eq!(d.line("wagon.speed"), Some(6));
        assert_eq!(d.line("wagon[1].speed"), Some(11));
        assert_eq!(d.line("wagon[0].probes[1]"), Some(7));
        assert_eq!(d.line("wagon[1].brake.force"), Some(14));
        assert_eq!(d.line("wagon[1].mass"), None);
    }

    #[test]
    fn values_outside_the_declared_range_name_key_value_rule_and_line() {
        let d = doc(&TEXT.replace("speed = 30", "speed = -30"));
        let wagons = d.root().tables("wagon").unwrap();
        let e = wagons[1].required_f64("speed").unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid value for `wagon[1].speed`: -30 (must be a finite number > 0 [m/s]) at line 11"
        );
        let d = doc(&TEXT.replace("[0.0, 1]", "[0.0, inf]"));
        let e = d.root().tables("wagon").unwrap()[0]
            .f64_list("probes")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`wagon[0].probes[1]`: inf") && e.contains("line 7"),
            "{e}"
        );
        let d = doc(&TEXT.replace("count = 5", "count = 2"));
        let e = d.root().table("plate").unwrap().unwrap().i64("count");
        assert!(e.unwrap_err().to_string().contains(">= 3"));
    }

    #[test]
    fn wrong_types_and_unknown_names_are_errors() {
        let d = doc(&TEXT.replace("speed = 20.0", "speed = \"fast\""));
        let e = d.root().tables("wagon").unwrap()[0]
            .f64("speed")
            .unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("`wagon[0].speed`")
                && e.contains("\"fast\"")
                && e.contains("a number [m/s]")
                && e.contains("line 6"),
            "{e}"
        );
        let d = doc(&TEXT.replace("\"wheel\"", "\"bogie\""));
        let e = d.root().tables("wagon").unwrap()[0]
            .choice("kind")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown variant `bogie`, expected `wheel` or `car`")
                && e.contains("line 5"),
            "{e}"
        );
    }

    #[test]
    fn finish_reports_unknown_keys_and_keys_of_another_kind_from_the_declarations() {
        let d = doc(&TEXT.replace("speed = 20.0", "speed = 20.0\nspeeed = 1.0"));
        let e = d.root().tables("wagon").unwrap()[0].finish().unwrap_err();
        assert!(matches!(e, Error::Parse { .. }));
        assert_eq!(
            e.to_string(),
            "t.toml: unknown field `speeed` in [wagon[0]] at line 7: a wheel takes speed, probes"
        );
        let d = doc(&TEXT.replace("speed = 20.0", "speed = 20.0\nbody_mass = 1.0"));
        let e = d.root().tables("wagon").unwrap()[0].finish().unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid value for `wagon[0].body_mass`: 1.0 (not a key of the wheel (kind = \"wheel\"); \
             a wheel takes speed, probes) at line 7"
        );
        // A sub-table of another kind, and an unknown table at the top.
        let d = doc(&TEXT.replace("speed = 20.0", "speed = 20.0\nbrake.force = 1.0"));
        let e = d.root().tables("wagon").unwrap()[0].finish().unwrap_err();
        assert!(
            e.to_string()
                .contains("not a table of the wheel (kind = \"wheel\")"),
            "{e}"
        );
        let d = doc(&format!("{TEXT}\n[colour]\nred = 1\n"));
        let e = d.root().finish().unwrap_err().to_string();
        assert!(
            e.contains("unknown field `colour` in the file at line 16"),
            "{e}"
        );
        // A car takes its own keys and its sub-table.
        let d = doc(TEXT);
        let car = &d.root().tables("wagon").unwrap()[1];
        assert_eq!(car.takes(), "a car takes speed, body_mass, brake");
    }

    #[test]
    fn a_missing_required_key_is_named_with_its_meaning_and_table_line() {
        let d = doc(&TEXT.replace("speed = 30\n", ""));
        let wagons = d.root().tables("wagon").unwrap();
        let e = wagons[1].required_f64("speed").unwrap_err().to_string();
        assert_eq!(
            e,
            "missing key `wagon[1].speed`: missing field `speed` ([wagon[1]] at line 9): test \
             speed [m/s] (must be a finite number > 0 [m/s])"
        );
    }

    #[test]
    fn domain_errors_get_the_key_path_and_line_of_their_table() {
        let d = doc(TEXT);
        let brake = d.root().tables("wagon").unwrap()[1]
            .table("brake")
            .unwrap()
            .unwrap();
        let e = brake.within(Error::invalid("force", 2.0, "must be small"));
        assert_eq!(
            e.to_string(),
            "invalid value for `wagon[1].brake.force`: 2 (must be small) at line 14"
        );
        let e = d.locate(Error::invalid("plate.count", 5, "odd"));
        assert!(e.to_string().ends_with("at line 2"), "{e}");
    }

    #[test]
    fn syntax_errors_carry_the_parsers_line() {
        let e = Document::parse_with("[a\n", Path::new("t.toml"), Schema::of(TEST)).unwrap_err();
        assert!(
            matches!(e, Error::Parse { .. }) && e.to_string().contains("line 1"),
            "{e}"
        );
    }

    /// Checks a list of families: every key's table is declared, no key twice, every
    /// selector is a declared `Choice` whose names cover the kinds its keys name.
    fn check_families(families: &'static [&'static Family]) -> Vec<String> {
        let schema = Schema::of(families);
        let mut problems = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for f in families {
            for k in f.keys {
                if !seen.insert(k.full_key()) {
                    problems.push(format!("{} declared twice", k.full_key()));
                }
                let Some(t) = schema.table(k.table) else {
                    problems.push(format!("{}: table not declared", k.full_key()));
                    continue;
                };
                if k.unit.is_empty() || k.meaning.is_empty() {
                    problems.push(format!("{}: no unit or meaning", k.full_key()));
                }
                if k.kinds.is_empty() {
                    continue;
                }
                let names = t
                    .selector
                    .and_then(|s| schema.key(t.name, s))
                    .and_then(|d| match d.value {
                        ValueKind::Choice(names) => Some(names),
                        _ => None,
                    });
                match names {
                    Some(names) => {
                        for kind in k.kinds {
                            if !names.contains(kind) {
                                problems
                                    .push(format!("{}: kind {kind} not a choice", k.full_key()));
                            }
                        }
                    }
                    None => {
                        problems.push(format!("{}: kinds without a Choice selector", k.full_key()))
                    }
                }
            }
        }
        problems
    }

    #[test]
    fn the_registered_declarations_are_consistent() {
        assert_eq!(check_families(FAMILIES), Vec::<String>::new());
        assert_eq!(check_families(TEST), Vec::<String>::new());
    }
}

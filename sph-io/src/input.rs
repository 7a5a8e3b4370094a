//! TOML input files (feature `serde`): deserialisation into any `serde` type with errors that
//! name the key and its line, the line of any key for checks made after parsing, and
//! command-line overrides of keys ([`apply_overrides`]) that leave the file's lines in place.
//!
//! ```
//! #[derive(serde::Deserialize, Debug)]
//! #[serde(deny_unknown_fields)]
//! struct Numerics { cfl: f64 }
//! #[derive(serde::Deserialize, Debug)]
//! #[serde(deny_unknown_fields)]
//! struct Scene { numerics: Numerics }
//!
//! let text = "# a scene\n[numerics]\ncfl = \"fast\"\n";
//! let e = sph_io::input::from_toml::<Scene>(text).unwrap_err();
//! assert_eq!((e.key.as_deref(), e.line), (Some("numerics.cfl"), Some(3)));
//! let ok: Scene = sph_io::input::from_toml("[numerics]\ncfl = 0.5\n").unwrap();
//! assert_eq!(ok.numerics.cfl, 0.5);
//! assert_eq!(sph_io::input::key_line("\n[numerics]\ncfl = 0.5\n", "numerics.cfl"), Some(3));
//! ```

use serde::de::DeserializeOwned;
use std::fmt;
use std::fmt::Write as _;
use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// What is wrong with an input file: the dotted key (when known), its 1-based line (when
/// known) and the message.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    /// Dotted key, e.g. `numerics.cfl`.
    pub key: Option<String>,
    /// 1-based line of the key (or of the syntax error).
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        if let Some(key) = &self.key {
            write!(f, "key `{key}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for InputError {}

/// 1-based line of byte offset `at` in `text`.
pub fn line_of(text: &str, at: usize) -> usize {
    text.as_bytes()[..at.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Deserialises `text` as TOML into `T`. On error, the key is the innermost one whose entry
/// contains the error's position (for a missing field, the table's path with the field's
/// name), and the line is the error's.
pub fn from_toml<T: DeserializeOwned>(text: &str) -> Result<T, InputError> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_string();
        let span = e.span();
        let line = span.as_ref().map(|s| line_of(text, s.start));
        let mut key = span.as_ref().and_then(|s| key_at(text, s.clone()));
        // `missing field `x``, `unknown field `x`, expected ...`: the field's own name.
        for pat in ["missing field `", "unknown field `"] {
            if let Some(rest) = message.strip_prefix(pat) {
                if let Some(end) = rest.find('`') {
                    let field = &rest[..end];
                    let is_table = pat.starts_with("missing") && key.as_ref().is_some_and(|k| is_table_at(text, k));
                    key = Some(match key {
                        // The error's position is the field itself (unknown) or the table
                        // that lacks it (missing).
                        Some(k) if is_table => format!("{k}.{field}"),
                        Some(k) if k == field || k.ends_with(&format!(".{field}")) => k,
                        Some(k) if pat.starts_with("missing") => format!("{k}.{field}"),
                        _ => field.to_string(),
                    });
                }
            }
        }
        // A syntax error leaves no parsed document to search: take the key written on the line.
        if key.is_none() {
            key = line.and_then(|l| key_on_line(text, l));
        }
        InputError { key, line, message }
    })
}

/// The dotted key written on 1-based `line` (its table's header before it), read from the
/// raw text.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let mut table = String::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.starts_with('[') {
            table = l.trim_matches(|c| c == '[' || c == ']').trim().to_string();
        }
        if i + 1 == line {
            if l.starts_with('[') {
                return (!table.is_empty()).then_some(table);
            }
            let name = l.split('=').next()?.trim();
            if name.is_empty() || name.starts_with('#') || !l.contains('=') {
                return None;
            }
            return Some(if table.is_empty() {
                name.to_string()
            } else {
                format!("{table}.{name}")
            });
        }
    }
    None
}

/// Whether the value at dotted `key` is a table.
fn is_table_at(text: &str, key: &str) -> bool {
    let Ok(root) = DeTable::parse(text) else {
        return false;
    };
    let mut table = root.get_ref();
    let mut parts = key.split('.').peekable();
    while let Some(p) = parts.next() {
        let Some((_, v)) = table.iter().find(|(k, _)| k.get_ref() == p) else {
            return false;
        };
        if parts.peek().is_none() {
            return v.get_ref().is_table();
        }
        match v.get_ref().as_table() {
            Some(t) => table = t,
            None => return false,
        }
    }
    false
}

/// Every key of the document: dotted path, span of the key, span of the value.
fn entries(text: &str) -> Vec<(String, Range<usize>, Range<usize>)> {
    fn walk(table: &DeTable<'_>, prefix: &str, out: &mut Vec<(String, Range<usize>, Range<usize>)>) {
        for (k, v) in table.iter() {
            let path = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            out.push((path.clone(), k.span(), v.span()));
            if let DeValue::Table(t) = v.get_ref() {
                walk(t, &path, out);
            }
        }
    }
    let mut out = Vec::new();
    if let Ok(root) = DeTable::parse(text) {
        walk(root.get_ref(), "", &mut out);
    }
    out
}

/// The dotted key at `span`: the key whose name contains its start, else the innermost key
/// whose value does.
fn key_at(text: &str, span: Range<usize>) -> Option<String> {
    let all = entries(text);
    let at = span.start;
    let contains = |r: &Range<usize>| r.start <= at && at < r.end.max(r.start + 1);
    if let Some((p, _, _)) = all.iter().find(|(_, k, _)| contains(k)) {
        return Some(p.clone());
    }
    all.iter()
        .filter(|(_, _, v)| contains(v))
        .min_by_key(|(_, _, v)| v.end - v.start)
        .map(|(p, _, _)| p.clone())
}

/// The span of the dotted `key`'s name in `text` (parsed as TOML).
pub fn key_span(text: &str, key: &str) -> Option<Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let mut table = root.get_ref();
    let mut parts = key.split('.').peekable();
    while let Some(p) = parts.next() {
        let (k, v): (&Spanned<_>, &Spanned<DeValue<'_>>) = table.iter().find(|(k, _)| k.get_ref() == p)?;
        if parts.peek().is_none() {
            return Some(k.span());
        }
        table = v.get_ref().as_table()?;
    }
    None
}

/// The 1-based line of the dotted `key` in `text`; for a key that is absent, the line of the
/// nearest table on its path that is present.
pub fn key_line(text: &str, key: &str) -> Option<usize> {
    let parts: Vec<&str> = key.split('.').collect();
    (1..=parts.len())
        .rev()
        .find_map(|k| key_span(text, &parts[..k].join(".")))
        .map(|s| line_of(text, s.start))
}

/// A document with command-line overrides (`--set key=value`) applied to its text: each
/// overridden value replaced where it stands, each new key added under its table, so that a
/// key of the original keeps its place and [`Overridden::original_line`] maps a line of the
/// new text back to the file's.
#[derive(Clone, Debug, PartialEq)]
pub struct Overridden {
    /// The document with the overrides applied.
    pub text: String,
    /// The overridden keys, dotted, with the value text as given.
    pub keys: Vec<(String, String)>,
    /// 1-based lines of the new text that the overrides added, ascending.
    added: Vec<usize>,
}

impl Overridden {
    /// The line of the original text that 1-based `line` of the new text is; `None` for a
    /// line an override added.
    pub fn original_line(&self, line: usize) -> Option<usize> {
        if self.added.contains(&line) {
            return None;
        }
        Some(line - self.added.iter().filter(|&&a| a < line).count())
    }

    /// The override that sets dotted `key` or a table above it, as `key=value`.
    pub fn override_of(&self, key: &str) -> Option<String> {
        self.keys
            .iter()
            .find(|(k, _)| key == k || key.starts_with(&format!("{k}.")) || k.starts_with(&format!("{key}.")))
            .map(|(k, v)| format!("{k}={v}"))
    }

    /// An error found in the new text, told in terms of the original: a key an override set
    /// is named with the override and no line, any other keeps its key with the file's line.
    pub fn map_error(&self, mut e: InputError) -> InputError {
        if let Some(o) = e.key.as_deref().and_then(|k| self.override_of(k)) {
            e.line = None;
            e.message = format!("{} (set by --set {o})", e.message);
        } else {
            e.line = e.line.and_then(|l| self.original_line(l));
        }
        e
    }
}

/// `s` as a TOML basic string, quoted and escaped.
pub fn toml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A TOML value as a `--set` gives it: the text itself where it is a one-line TOML value
/// (`10`, `0.5`, `true`, `"x"`, `[1, 2]`), else the text as a string (`acoustic`, `out/run`).
fn override_value(value: &str) -> String {
    let value = value.trim();
    let probe = format!("v = {value}\n");
    if !value.is_empty() && !value.contains('\n') && DeTable::parse(&probe).is_ok() {
        return value.to_string();
    }
    toml_string(value)
}

/// Applies overrides `key=value` (dotted keys, as `parameters.resolution=10`) to TOML `text`.
/// A key that is there gets its value replaced in place; a new key is added on the line after
/// its table's `[header]`, or at the end under a new header when the table is absent. The
/// text must parse; a key that is a table, a key under a value that is not a table, a table
/// written inline and a malformed override are errors that name the override.
pub fn apply_overrides(text: &str, overrides: &[String]) -> Result<Overridden, InputError> {
    let bad = |o: &str, message: String| InputError {
        key: None,
        line: None,
        message: format!("--set {o}: {message}"),
    };
    let mut out = Overridden {
        text: text.to_string(),
        keys: Vec::new(),
        added: Vec::new(),
    };
    for o in overrides {
        let Some((key, value)) = o.split_once('=') else {
            return Err(bad(o, "expected key=value, e.g. parameters.resolution=10".into()));
        };
        let key = key.trim();
        let parts: Vec<&str> = key.split('.').collect();
        let bare = |p: &str| !p.is_empty() && p.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !parts.iter().all(|p| bare(p)) {
            return Err(bad(o, format!("`{key}` is not a dotted key of bare names")));
        }
        if let Err(e) = DeTable::parse(&out.text) {
            return Err(bad(o, format!("the document does not parse ({})", e.message().trim())));
        }
        let value_text = override_value(value);
        let all = entries(&out.text);
        if let Some((_, _, span)) = all.iter().find(|(p, _, _)| p == key) {
            if is_table_at(&out.text, key) {
                return Err(bad(o, format!("`{key}` is a table, not a value")));
            }
            // A value written over several lines keeps its lines, so that the keys after it
            // keep theirs.
            let lines = out.text[span.clone()].matches('\n').count();
            out.text
                .replace_range(span.clone(), &format!("{value_text}{}", "\n".repeat(lines)));
        } else {
            let (table, name) = (parts[..parts.len() - 1].join("."), parts[parts.len() - 1]);
            let line = format!("{name} = {value_text}\n");
            if table.is_empty() {
                // Root keys go first, before any table header.
                out.text.insert_str(0, &line);
                out.added.iter_mut().for_each(|a| *a += 1);
                out.added.push(1);
            } else if let Some((_, k, _)) = all.iter().find(|(p, _, _)| *p == table) {
                let header_line = line_of(&out.text, k.start);
                let header = out.text.lines().nth(header_line - 1).unwrap_or("").trim();
                if !(header.starts_with('[') && !header.starts_with("[[") && is_table_at(&out.text, &table)) {
                    return Err(bad(
                        o,
                        format!(
                            "`{table}` is not a [table] with a header of its own, so `{name}` cannot be added to it"
                        ),
                    ));
                }
                let at = out.text[k.start..]
                    .find('\n')
                    .map_or(out.text.len(), |n| k.start + n + 1);
                if at == out.text.len() && !out.text.ends_with('\n') {
                    out.text.push('\n');
                }
                let at = at.min(out.text.len());
                out.text.insert_str(at, &line);
                let new = header_line + 1;
                out.added.iter_mut().filter(|a| **a >= new).for_each(|a| *a += 1);
                out.added.push(new);
            } else {
                if !out.text.is_empty() && !out.text.ends_with('\n') {
                    out.text.push('\n');
                }
                let first = out.text.lines().count() + 1;
                let _ = write!(out.text, "[{table}]\n{line}");
                out.added.extend([first, first + 1]);
            }
        }
        if let Err(e) = DeTable::parse(&out.text) {
            return Err(bad(
                o,
                format!("does not give a valid document ({})", e.message().trim()),
            ));
        }
        out.keys.push((key.to_string(), value.to_string()));
    }
    out.added.sort_unstable();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        a: f64,
        b: Option<u32>,
    }
    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        name: String,
        inner: Inner,
    }

    #[test]
    fn errors_name_the_key_and_its_line() {
        let cases = [
            ("name = \"x\"\n[inner]\na = 1.0\nc = 2\n", "inner.c", 4),
            ("name = \"x\"\n\n[inner]\nb = 2\n", "inner.a", 3),
            ("name = \"x\"\n[inner]\na = 1.0\nb = -2\n", "inner.b", 4),
            ("name = 3\n[inner]\na = 1.0\n", "name", 1),
            ("name = \"x\"\n[inner]\na = \"one\"\n", "inner.a", 3),
        ];
        for (text, key, line) in cases {
            let e = from_toml::<Outer>(text).unwrap_err();
            assert_eq!(e.key.as_deref(), Some(key), "{text:?}: {e}");
            assert_eq!(e.line, Some(line), "{text:?}: {e}");
        }
        let e = from_toml::<Outer>("name = \"x\"\n[inner\n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
    }

    #[test]
    fn key_line_finds_keys_and_falls_back_to_their_table() {
        let text = "# c\nname = \"x\"\n\n[inner]\n  a = 1.0 # a\nb = 3\n";
        assert_eq!(key_line(text, "name"), Some(2));
        assert_eq!(key_line(text, "inner"), Some(4));
        assert_eq!(key_line(text, "inner.a"), Some(5));
        assert_eq!(key_line(text, "inner.b"), Some(6));
        assert_eq!(key_line(text, "inner.zz"), Some(4));
        assert_eq!(key_line(text, "other.zz"), None);
    }

    fn set(text: &str, overrides: &[&str]) -> Result<Overridden, InputError> {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        apply_overrides(text, &o)
    }

    #[test]
    fn overrides_replace_values_in_place_and_add_keys_under_their_table() {
        let text = "# c\nname = \"x\"\n\n[inner]\na = 1.0 # a\n";
        let o = set(text, &["inner.a=2.5", "inner.b=7", "name=y", "extra.flag=true"]).unwrap();
        assert_eq!(
            o.text,
            "# c\nname = \"y\"\n\n[inner]\nb = 7\na = 2.5 # a\n[extra]\nflag = true\n"
        );
        // `name` was there (replaced in place): the root gained nothing; `inner.b` went in
        // after the header, so the old line 5 is now line 6.
        assert_eq!(key_line(&o.text, "inner.a"), Some(6));
        assert_eq!(o.original_line(6), Some(5));
        assert_eq!(o.original_line(5), None);
        assert_eq!((o.original_line(7), o.original_line(8)), (None, None));
        let parsed: Outer = from_toml(&set(text, &["inner.a=2.5"]).unwrap().text).unwrap();
        assert_eq!((parsed.name.as_str(), parsed.inner.a), ("x", 2.5));
    }

    #[test]
    fn a_root_key_goes_first_and_shifts_the_lines_after_it() {
        let o = set("[inner]\na = 1.0\n", &["name=plain words"]).unwrap();
        assert_eq!(o.text, "name = \"plain words\"\n[inner]\na = 1.0\n");
        assert_eq!((o.original_line(1), o.original_line(3)), (None, Some(2)));
        let parsed: Outer = from_toml(&o.text).unwrap();
        assert_eq!(parsed.name, "plain words");
    }

    #[test]
    fn errors_in_overridden_keys_name_the_override_and_others_keep_the_file_line() {
        let text = "name = \"x\"\n[inner]\na = 1.0\nb = -2\n";
        let o = set(text, &["inner.a=one", "inner.zz=1"]).unwrap();
        let e = o.map_error(from_toml::<Outer>(&o.text).unwrap_err());
        assert!(e.line.is_none() && e.message.contains("--set inner."), "{e}");
        let o = set(text, &["name=z"]).unwrap();
        let e = o.map_error(from_toml::<Outer>(&o.text).unwrap_err());
        assert_eq!((e.key.as_deref(), e.line), (Some("inner.b"), Some(4)), "{e}");
        // A key added under [inner] moves the file's line 4 to 5: the error says 4.
        let o = set(text, &["inner.c=3"]).unwrap();
        let e = o.map_error(from_toml::<Outer>(&o.text).unwrap_err());
        assert_eq!((e.key.as_deref(), e.line), (Some("inner.b"), Some(4)), "{e}");
        let o = set("name = \"x\"\n[inner]\na = 1.0\n", &["inner.c=3"]).unwrap();
        let e = o.map_error(from_toml::<Outer>(&o.text).unwrap_err());
        assert_eq!((e.key.as_deref(), e.line), (Some("inner.c"), None), "{e}");
        assert!(e.message.contains("--set inner.c=3"), "{e}");
    }

    #[test]
    fn malformed_overrides_are_refused_with_the_reason() {
        let text = "name = \"x\"\n[inner]\na = 1.0\n";
        for (o, what) in [
            ("inner.a", "key=value"),
            ("inner..a=1", "dotted key"),
            ("in ner=1", "dotted key"),
            ("inner=1", "is a table"),
            ("name.x=1", "not a [table]"),
        ] {
            let e = set(text, &[o]).unwrap_err();
            assert!(e.message.contains(what) && e.message.contains(o), "{o}: {e}");
        }
        assert!(set("a = [\n", &["a=1"]).unwrap_err().message.contains("does not parse"));
        // A multi-line value replaced by a one-line one keeps the lines after it in place.
        let o = set("v = [\n 1,\n 2,\n]\nw = 3\n", &["v=[5]"]).unwrap();
        assert_eq!(key_line(&o.text, "w"), Some(5));
        assert_eq!(toml_string("a\"b\\c"), r#""a\"b\\c""#);
    }
}

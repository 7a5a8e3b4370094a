//! TOML input files (feature `serde`): deserialisation into any `serde` type with errors that
//! name the key and its line, and the line of any key for checks made after parsing.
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
}

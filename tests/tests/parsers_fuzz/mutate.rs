//! Mutations of a text input file: what a typo, a bad edit or a damaged file does to it.

use proptest::prelude::*;
use proptest::sample::Index;

/// Values that stand in for a TOML value or a number: non-finite, negative, zero, huge, tiny,
/// out of the integer range, of the wrong type, empty.
const TOML_VALUES: [&str; 22] = [
    "nan",
    "-nan",
    "inf",
    "-inf",
    "-1.0",
    "-1",
    "0",
    "0.0",
    "-0.0",
    "1e300",
    "-1e300",
    "1e-300",
    "9223372036854775807",
    "18446744073709551616",
    "\"\"",
    "\"fuzz\"",
    "true",
    "[]",
    "{}",
    "[nan, 1.0]",
    "1979-05-27",
    "",
];

/// The same for an XML attribute value (URDF numbers are attribute text).
const XML_VALUES: [&str; 12] = [
    "NaN", "-NaN", "inf", "-inf", "-1", "0", "1e300", "1e-300", "", "fuzz", "1 2", "1e",
];

/// The syntax a file is written in, for the mutations that depend on it.
#[derive(Debug, Clone, Copy)]
pub enum Format {
    /// TOML (`key = value` lines).
    Toml,
    /// XML (URDF: `name="value"` attributes).
    Xml,
}

impl Format {
    fn values(self) -> &'static [&'static str] {
        match self {
            Format::Toml => &TOML_VALUES,
            Format::Xml => &XML_VALUES,
        }
    }

    fn unknown_key(self) -> &'static str {
        match self {
            Format::Toml => "zz_fuzz = 1",
            Format::Xml => "<zz_fuzz value=\"1\"/>",
        }
    }
}

/// One edit of a file.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// Remove a line (drops a key or an element).
    DropLine(Index),
    /// Repeat a line (a duplicate key or element).
    DuplicateLine(Index),
    /// Insert an unknown key or element before a line.
    UnknownKey(Index),
    /// Replace the value of a `key = value` line or of a `name="value"` attribute.
    ReplaceValue(Index, Index),
    /// Replace one number anywhere (also inside arrays and attribute lists).
    ReplaceNumber(Index, Index),
    /// Cut the file short.
    Truncate(Index),
    /// Insert arbitrary bytes.
    InsertBytes(Index, Vec<u8>),
    /// Replace the whole file by arbitrary bytes.
    Garbage(Vec<u8>),
}

/// One to three mutations, random bytes rarer than edits.
pub fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    let one = prop_oneof![
        3 => any::<Index>().prop_map(Mutation::DropLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        2 => any::<Index>().prop_map(Mutation::UnknownKey),
        6 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::ReplaceValue(a, b)),
        6 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::ReplaceNumber(a, b)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => (any::<Index>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(a, b)| Mutation::InsertBytes(a, b)),
        1 => prop::collection::vec(any::<u8>(), 0..256).prop_map(Mutation::Garbage),
    ];
    prop::collection::vec(one, 1..=3)
}

/// Applies `edits` to `text` in order.
pub fn apply(text: &str, format: Format, edits: &[Mutation]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for m in edits {
        bytes = apply_one(&bytes, format, m);
    }
    bytes
}

fn apply_one(bytes: &[u8], format: Format, m: &Mutation) -> Vec<u8> {
    let text = String::from_utf8_lossy(bytes).into_owned();
    let lines: Vec<&str> = text.lines().collect();
    let edit_lines = |at: &Index, f: &dyn Fn(&mut Vec<String>, usize)| {
        let mut owned: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        if !owned.is_empty() {
            let k = at.index(owned.len());
            f(&mut owned, k);
        }
        (owned.join("\n") + "\n").into_bytes()
    };
    let splice = |spans: Vec<(usize, usize)>, slot: &Index, value: &str| {
        if spans.is_empty() {
            return text.clone().into_bytes();
        }
        let (a, b) = spans[slot.index(spans.len())];
        format!("{}{value}{}", &text[..a], &text[b..]).into_bytes()
    };
    match m {
        Mutation::DropLine(at) => edit_lines(at, &|l, k| {
            l.remove(k);
        }),
        Mutation::DuplicateLine(at) => edit_lines(at, &|l, k| {
            let line = l[k].clone();
            l.insert(k, line);
        }),
        Mutation::UnknownKey(at) => {
            edit_lines(at, &|l, k| l.insert(k, format.unknown_key().into()))
        }
        Mutation::ReplaceValue(slot, v) => {
            let values = format.values();
            splice(
                value_spans(&text, format),
                slot,
                values[v.index(values.len())],
            )
        }
        Mutation::ReplaceNumber(slot, v) => {
            let values = format.values();
            splice(number_spans(&text), slot, values[v.index(values.len())])
        }
        Mutation::Truncate(at) => bytes[..at.index(bytes.len() + 1)].to_vec(),
        Mutation::InsertBytes(at, extra) => {
            let k = at.index(bytes.len() + 1);
            [&bytes[..k], extra.as_slice(), &bytes[k..]].concat()
        }
        Mutation::Garbage(all) => all.clone(),
    }
}

/// Byte spans of the values: the rest of each `key = value` line (TOML) or the inside of each
/// `name="value"` (XML).
fn value_spans(text: &str, format: Format) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        match format {
            Format::Toml => {
                let key = body.trim_start();
                let bare = key.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
                if let (true, Some(eq)) = (bare, body.find('=')) {
                    spans.push((start + eq + 1, start + body.len()));
                }
            }
            Format::Xml => {
                let mut from = 0;
                while let Some(q) = body[from..].find("=\"") {
                    let open = from + q + 2;
                    let Some(len) = body[open..].find('"') else {
                        break;
                    };
                    spans.push((start + open, start + open + len));
                    from = open + len + 1;
                }
            }
        }
        start += line.len();
    }
    spans
}

/// Byte spans of the numbers: runs of digits, signs, points and exponents that parse as f64
/// and are not part of a word.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let number_byte = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'-' | b'+' | b'e' | b'E');
    let word_byte = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut spans = Vec::new();
    let mut k = 0;
    while k < b.len() {
        let starts = (b[k].is_ascii_digit() || matches!(b[k], b'-' | b'+' | b'.'))
            && (k == 0 || !word_byte(b[k - 1]));
        if !starts {
            k += 1;
            continue;
        }
        let mut e = k;
        while e < b.len() && number_byte(b[e]) {
            e += 1;
        }
        if text[k..e].parse::<f64>().is_ok() && (e == b.len() || !word_byte(b[e])) {
            spans.push((k, e));
        }
        k = e.max(k + 1);
    }
    spans
}

//! Mutations of valid inputs: edits of the raw text (truncation, flipped and inserted bytes,
//! repeats, random bytes) and of the JSON inside (a node replaced by an extreme, a wrong type,
//! a huge count, deep nesting, an unknown field).
use proptest::prelude::*;
use proptest::sample::Index;
use serde_json::Value;

/// One edit of a text's bytes.
#[derive(Clone, Debug)]
pub enum Edit {
    /// Cut at a position (every length is reachable).
    Truncate(Index),
    /// XOR one byte.
    Flip(Index, u8),
    /// Insert bytes at a position.
    Insert(Index, Vec<u8>),
    /// Remove a range.
    Delete(Index, Index),
    /// Repeat a range many times at its end (over-long input).
    Repeat(Index, Index, u16),
    /// Replace the whole input with random bytes.
    Random(Vec<u8>),
}

pub fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<Index>().prop_map(Edit::Truncate),
        (any::<Index>(), 1..=255u8).prop_map(|(i, x)| Edit::Flip(i, x)),
        (any::<Index>(), prop::collection::vec(any::<u8>(), 1..16)).prop_map(|(i, b)| Edit::Insert(i, b)),
        (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::Delete(a, b)),
        (any::<Index>(), any::<Index>(), 1..2000u16).prop_map(|(a, b, n)| Edit::Repeat(a, b, n)),
        prop::collection::vec(any::<u8>(), 0..256).prop_map(Edit::Random),
    ]
}

/// `bytes` with `e` applied.
pub fn apply(bytes: &[u8], e: &Edit) -> Vec<u8> {
    let at = |i: &Index| if bytes.is_empty() { 0 } else { i.index(bytes.len() + 1) };
    let mut out = bytes.to_vec();
    match e {
        Edit::Truncate(i) => out.truncate(at(i)),
        Edit::Flip(i, x) => {
            if !out.is_empty() {
                let k = i.index(out.len());
                out[k] ^= x;
            }
        }
        Edit::Insert(i, b) => {
            let k = at(i);
            out.splice(k..k, b.iter().copied());
        }
        Edit::Delete(a, b) => {
            let (a, b) = (at(a), at(b));
            out.drain(a.min(b)..a.max(b));
        }
        Edit::Repeat(a, b, n) => {
            let (a, b) = (at(a), at(b));
            let piece = bytes[a.min(b)..a.max(b)].to_vec();
            let k = a.max(b);
            out.splice(k..k, piece.iter().copied().cycle().take(piece.len() * *n as usize));
        }
        Edit::Random(b) => out.clone_from(b),
    }
    out
}

/// Several edits of a text, as text again (invalid UTF-8 replaced, as a browser would hand it).
pub fn edited(text: &str, edits: &[Edit]) -> String {
    let bytes = edits.iter().fold(text.as_bytes().to_vec(), |b, e| apply(&b, e));
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The JSON that replaces a node: raw text, so that it may be what JSON cannot say (NaN).
pub fn poison() -> impl Strategy<Value = String> {
    let fixed = prop::sample::select(vec![
        "0",
        "-0",
        "-1",
        "0.5",
        "1e-320",
        "1e9",
        "1000000000",
        "4294967296",
        "18446744073709551616",
        "-9223372036854775809",
        "1e308",
        "1e999",
        "-1e999",
        "NaN",
        "Infinity",
        "12000",
        "12001",
        "2000",
        "\"\"",
        "\"x\"",
        "\"full\"",
        "\"NaN\"",
        "null",
        "true",
        "[]",
        "{}",
        "[1]",
        "[1,2,3]",
        "{\"a\":1}",
        "[[0,0]]",
        "\"\\ud800\"",
    ])
    .prop_map(str::to_string);
    prop_oneof![
        4 => fixed,
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
        1 => any::<i64>().prop_map(|x| x.to_string()),
        1 => (1..200_000usize).prop_map(|n| "[".repeat(n) + &"]".repeat(n)),
        1 => (1..100_000usize).prop_map(|n| format!("[{}0]", "0,".repeat(n))),
        1 => (1..100_000usize).prop_map(|n| format!("\"{}\"", "x".repeat(n))),
    ]
}

/// A change of one JSON node, or a new field in one object.
#[derive(Clone, Debug)]
pub struct JsonEdit {
    /// The node: a named field (its JSON pointer, created if its object exists), or one of all.
    field: Option<&'static str>,
    at: Index,
    raw: String,
    /// Insert `"unknown_field": raw` into the object at `at` instead of replacing it.
    unknown: bool,
}

pub fn json_edit() -> impl Strategy<Value = JsonEdit> {
    (any::<Index>(), poison(), prop::bool::weighted(0.15)).prop_map(|(at, raw, unknown)| JsonEdit {
        field: None,
        at,
        raw,
        unknown,
    })
}

/// An edit of one of `fields` (JSON pointers): the sizes, counts and ranges a parser must check
/// are a few nodes among thousands, so they are aimed at as well as hit at random.
pub fn field_edit(fields: &'static [&'static str]) -> impl Strategy<Value = JsonEdit> {
    let bounds = prop::sample::select(vec![
        "0",
        "1",
        "-1",
        "1000",
        "1001",
        "2000",
        "12000",
        "12001",
        "4294967295",
        "4294967296",
        "1000000000",
        "1e9",
        "0.5",
        "1e999",
        "NaN",
        "null",
        "\"1\"",
    ])
    .prop_map(str::to_string);
    let raw = prop_oneof![bounds, poison()];
    (prop::sample::select(fields), any::<Index>(), raw).prop_map(|(field, at, raw)| JsonEdit {
        field: Some(field),
        at,
        raw,
        unknown: false,
    })
}

const MARK: &str = "\u{1}poison\u{1}";

/// Every node of a JSON value, as JSON pointers, parents before children.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| pointers(x, format!("{at}/{i}"), out)),
        Value::Object(o) => {
            o.iter().for_each(|(k, x)| pointers(x, format!("{at}/{}", k.replace('~', "~0").replace('/', "~1")), out))
        }
        _ => {}
    }
}

/// `json` with every edit applied (a node chosen among all, arrays' elements included).
pub fn json_edited(json: &str, edits: &[JsonEdit]) -> String {
    let Ok(mut v) = serde_json::from_str::<Value>(json) else { return json.to_string() };
    let mut raws = Vec::new();
    for e in edits {
        let mark = Value::String(format!("{MARK}{}", raws.len()));
        raws.push(e.raw.clone());
        if let Some(field) = e.field {
            let (parent, name) = field.rsplit_once('/').unwrap_or(("", field));
            match v.pointer_mut(parent) {
                Some(Value::Object(o)) => {
                    o.insert(name.to_string(), mark);
                }
                Some(Value::Array(a)) => {
                    if let Some(slot) = name.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                        *slot = mark;
                    }
                }
                _ => {}
            }
            continue;
        }
        let mut all = Vec::new();
        pointers(&v, String::new(), &mut all);
        let p = &all[e.at.index(all.len())];
        match v.pointer_mut(p) {
            Some(Value::Object(o)) if e.unknown => {
                o.insert("unknown_field".into(), mark);
            }
            Some(node) => *node = mark,
            None => {}
        }
    }
    let mut text = serde_json::to_string(&v).unwrap();
    for (k, raw) in raws.iter().enumerate() {
        text = text.replace(&format!("\"\\u0001poison\\u0001{k}\""), raw);
    }
    text
}

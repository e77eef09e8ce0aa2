//! Edits of the JSON inside a valid input: a node replaced by an extreme, a wrong type, a huge
//! count, deep nesting, an unknown field. (The byte edits of the raw text are the shared
//! tests/support/mutate.rs.)
use proptest::prelude::*;
use proptest::sample::Index;
use serde_json::Value;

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

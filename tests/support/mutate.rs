//! The property tests' one byte mutator, shared by tests/props/ (the core) and web/tests/props/
//! (the page) through `#[path]`: edits of a real input's text (bytes set, truncation, deleted,
//! duplicated and repeated spans, numbers replaced by extremes, snippets or random bytes
//! inserted, the whole replaced by random bytes). Each edit takes its position as a
//! `proptest::sample::Index`, so a failure shrinks to few, early edits. (web/tests/props/
//! json_edit.rs edits the JSON nodes inside instead.)
use proptest::prelude::*;
use proptest::sample::Index;

/// Numbers and non-numbers a number token is replaced by.
pub const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e309",
    "-0",
    "-0.0",
    "0",
    "1e-320",
    "5e-324",
    "-1",
    "1e9",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "123456789012345678901234567890",
    "9007199254740993",
    "0.5",
    "2.5",
    "NaN",
    "Infinity",
    "-Infinity",
    "nan",
    "\"1\"",
    "\"\"",
    "null",
    "true",
    "[]",
    "{}",
    "[1e308, 1e308]",
];

/// Text inserted at a position: unknown fields, wrong types, huge declared sizes, long
/// arrays and nesting past serde_json's recursion limit (128).
fn snippets() -> Vec<String> {
    let mut s: Vec<String> = [
        "\"unknown\": 1,",
        "\"count\": 1e9,",
        "\"count\": 4000000000,",
        "\"count\": 12001,",
        "\"cell\": [1e3, 1e3, 1e3],",
        "\"cell\": [1e9, 2, 1e9],",
        "\"positions\": [],",
        "\"kind\": \"spout\",",
        "\"method\": \"spectral\",",
        "\"far_field\": {\"method\": \"table\", \"spacing\": 0.02},",
        "\"cohesive\": {\"indices\": [0, 1, 99999999]},",
        "\"z_range\": [5, 1],",
        ",",
        ":",
        "\"",
        "\\u0000",
        "\\ud800",
        "{",
        "}",
        "[",
        "]",
        "\u{feff}",
        "é",
    ]
    .map(String::from)
    .to_vec();
    s.push(format!("\"fixed\": [{}],", vec!["[1, 1]"; 20_000].join(",")));
    s.push(format!("[{}]", vec!["0"; 20_000].join(",")));
    s.push(format!("{}1{}", "[".repeat(127), "]".repeat(127)));
    s.push(format!("{}1{}", "[".repeat(129), "]".repeat(129)));
    s.push(format!("{}1{}", "[".repeat(100_000), "]".repeat(100_000)));
    s.push("{\"a\":".repeat(10_000));
    s.push(format!("\"description\": \"{}\",", "x".repeat(100_000)));
    s
}

/// One edit of the text.
#[derive(Clone, Debug)]
pub enum Op {
    /// Set one byte.
    Flip(Index, u8),
    /// Cut at a position (every length is reachable).
    Truncate(Index),
    Delete(Index, usize),
    Duplicate(Index, usize),
    /// A span repeated many times at its end (over-long input).
    Repeat(Index, usize, u16),
    /// A number token replaced by one of [`EXTREMES`].
    Number(Index, Index),
    /// One of the snippets inserted.
    Insert(Index, Index),
    /// Random bytes inserted.
    Bytes(Index, Vec<u8>),
    /// The whole input replaced by random bytes.
    Random(Vec<u8>),
}

pub fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Op::Flip(i, b)),
        2 => any::<Index>().prop_map(Op::Truncate),
        2 => (any::<Index>(), 1..200usize).prop_map(|(i, n)| Op::Delete(i, n)),
        2 => (any::<Index>(), 1..200usize).prop_map(|(i, n)| Op::Duplicate(i, n)),
        1 => (any::<Index>(), 1..200usize, 1..2000u16).prop_map(|(i, n, k)| Op::Repeat(i, n, k)),
        6 => (any::<Index>(), any::<Index>()).prop_map(|(i, e)| Op::Number(i, e)),
        6 => (any::<Index>(), any::<Index>()).prop_map(|(i, s)| Op::Insert(i, s)),
        1 => (any::<Index>(), prop::collection::vec(any::<u8>(), 1..16)).prop_map(|(i, b)| Op::Bytes(i, b)),
        1 => prop::collection::vec(any::<u8>(), 0..256).prop_map(Op::Random),
    ]
}

/// Up to `n` edits.
pub fn ops(n: usize) -> impl Strategy<Value = Vec<Op>> {
    prop::collection::vec(op(), 1..=n)
}

/// Byte ranges of the number tokens (a digit or `-` starting a run of number characters,
/// outside strings).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let (mut out, mut i, mut in_str) = (Vec::new(), 0, false);
    while i < text.len() {
        let c = text[i];
        if in_str {
            in_str = !(c == b'"' && text[i - 1] != b'\\');
            i += 1;
        } else if c == b'"' {
            in_str = true;
            i += 1;
        } else if c.is_ascii_digit() || c == b'-' {
            let j = i + text[i..].iter().take_while(|b| b"0123456789+-.eE".contains(b)).count();
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The text after `ops`, lossily back to UTF-8 (a flipped byte may break a character).
pub fn apply(text: &str, ops: &[Op]) -> String {
    let mut b = text.as_bytes().to_vec();
    let snippets = snippets();
    for op in ops {
        let at = |i: &Index, len: usize| i.index(len + 1);
        match op {
            Op::Flip(i, v) if !b.is_empty() => {
                let k = i.index(b.len());
                b[k] = *v;
            }
            Op::Flip(..) => {}
            Op::Truncate(i) => b.truncate(at(i, b.len())),
            Op::Delete(i, n) => {
                let k = at(i, b.len());
                b.drain(k..(k + n).min(b.len()));
            }
            Op::Duplicate(i, n) => {
                let k = at(i, b.len());
                let span = b[k..(k + n).min(b.len())].to_vec();
                b.splice(k..k, span);
            }
            Op::Repeat(i, n, times) => {
                let k = at(i, b.len());
                let end = (k + n).min(b.len());
                let span = b[k..end].to_vec();
                b.splice(end..end, span.iter().copied().cycle().take(span.len() * *times as usize));
            }
            Op::Bytes(i, bytes) => {
                let k = at(i, b.len());
                b.splice(k..k, bytes.iter().copied());
            }
            Op::Random(bytes) => b.clone_from(bytes),
            Op::Number(i, e) => {
                let nums = numbers(&b);
                if !nums.is_empty() {
                    let (s, t) = nums[i.index(nums.len())];
                    b.splice(s..t, e.get(EXTREMES).bytes());
                }
            }
            Op::Insert(i, s) => {
                let k = at(i, b.len());
                b.splice(k..k, s.get(&snippets).bytes());
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

#[test]
fn finds_numbers_outside_strings() {
    let t = br#"{"a-1": [1.5e3, -2], "b": "x\"9", "c": 7}"#;
    let got: Vec<&[u8]> = numbers(t).into_iter().map(|(s, e)| &t[s..e]).collect();
    assert_eq!(got, [&b"1.5e3"[..], b"-2", b"7"]);
}

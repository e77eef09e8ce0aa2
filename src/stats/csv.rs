//! CSV text for the accumulators' outputs: a header line, then one row per index.

/// Columns of equal length as CSV (shortest round-trip float formatting).
pub fn table(header: &[&str], columns: &[&[f64]]) -> String {
    let rows = columns.iter().map(|c| c.len()).min().unwrap_or(0);
    let mut out = header.join(",");
    out.push('\n');
    for i in 0..rows {
        for (j, c) in columns.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            out.push_str(&c[i].to_string());
        }
        out.push('\n');
    }
    out
}

//! Registers every prepared start (assets/states/*.json) for `scene::prepared::PREPARED`: a
//! prepared start is data, so adding one is adding a file (`stokesbed prepare` writes them).
use std::fmt::Write;
use std::path::Path;

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/states");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<_> =
        std::fs::read_dir(&dir).map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect()).unwrap_or_default();
    files.retain(|p| p.extension().is_some_and(|e| e == "json"));
    files.sort();
    let mut out = String::from("/// (file stem, text) of every assets/states/*.json, by name.\n");
    out += "pub const PREPARED: &[(&str, &str)] = &[\n";
    for p in &files {
        println!("cargo:rerun-if-changed={}", p.display());
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        let _ = writeln!(out, "    ({stem:?}, include_str!({:?})),", p.display().to_string());
    }
    out += "];\n";
    let target = Path::new(&std::env::var("OUT_DIR").unwrap_or_default()).join("prepared.rs");
    if let Err(e) = std::fs::write(&target, out) {
        panic!("cannot write {}: {e}", target.display());
    }
}

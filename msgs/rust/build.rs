//! Generates the Rust message types from `../msg` (package `riskmerge_msgs`) and
//! `../std/<package>/msg` (the standard packages), so nothing is written twice.

use std::path::{Path, PathBuf};

use riskmerge_msggen::{MessageSet, generate_rust, generate_rust_in};

fn main() {
    if let Err(e) = run() {
        // Cargo shows this text; a build-script error must name the file and line.
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR")?);
    let msgs_root = manifest.join("..");
    let own = msgs_root.join("msg");
    let std_root = msgs_root.join("std");
    println!("cargo:rerun-if-changed={}", own.display());
    println!("cargo:rerun-if-changed={}", std_root.display());

    let mut set = MessageSet::new();
    let mut files = set.load_package("riskmerge_msgs", &own)?;
    files.extend(set.load_tree(&std_root)?);
    for dir in package_dirs(&std_root)? {
        println!("cargo:rerun-if-changed={}", dir.display());
    }
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
    }
    set.resolve()?;
    let out_dir = PathBuf::from(std::env::var("OUT_DIR")?);
    write_if_changed(
        &out_dir.join("riskmerge_msgs_generated.rs"),
        &generate_rust(&set)?,
    )?;

    // Test-only types (field kinds the real messages do not use), in `crate::test_types`.
    let test_dir = manifest.join("testdata");
    println!("cargo:rerun-if-changed={}", test_dir.display());
    let mut test_set = MessageSet::new();
    for f in test_set.load_tree(&test_dir)? {
        println!("cargo:rerun-if-changed={}", f.display());
    }
    test_set.load_tree(&std_root)?;
    test_set.resolve()?;
    let code = generate_rust_in(&test_set, "crate::test_types")?;
    write_if_changed(&out_dir.join("riskmerge_test_types_generated.rs"), &code)?;
    Ok(())
}

/// Only rewrites when the content changes, so dependants are not rebuilt needlessly.
fn write_if_changed(path: &Path, code: &str) -> std::io::Result<()> {
    if std::fs::read_to_string(path).ok().as_deref() != Some(code) {
        std::fs::write(path, code)?;
    }
    Ok(())
}

fn package_dirs(root: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut dirs = Vec::new();
    for entry in std::fs::read_dir(root)? {
        let path = entry?.path().join("msg");
        if path.is_dir() {
            dirs.push(path);
        }
    }
    Ok(dirs)
}

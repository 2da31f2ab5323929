//! `riskmerge-msggen`: loads `.msg` packages and prints, as JSON lines, each type's name,
//! RIHS01 hash and ros2msg schema text (or, with `--rust`, the generated Rust code).
//!
//! Usage: `riskmerge-msggen [--tree DIR]... [--package NAME=DIR]... [--rust]`
//! `--tree DIR` reads `DIR/<pkg>/msg/*.msg`; `--package NAME=DIR` reads `DIR/*.msg` as NAME.

use std::path::PathBuf;
use std::process::ExitCode;

use riskmerge_msggen::hash::json_string;
use riskmerge_msggen::{MessageSet, generate_rust, rihs01, ros2msg_text};

enum Source {
    Tree(PathBuf),
    Package(String, PathBuf),
}

fn parse_args(args: &[String]) -> Result<(Vec<Source>, bool), String> {
    let mut sources = Vec::new();
    let mut rust = false;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--tree" => {
                let dir = it.next().ok_or("--tree needs a directory")?;
                sources.push(Source::Tree(PathBuf::from(dir)));
            }
            "--package" => {
                let spec = it.next().ok_or("--package needs NAME=DIR")?;
                let (name, dir) = spec
                    .split_once('=')
                    .ok_or_else(|| format!("--package `{spec}`: expected NAME=DIR"))?;
                sources.push(Source::Package(name.to_string(), PathBuf::from(dir)));
            }
            "--rust" => rust = true,
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if sources.is_empty() {
        return Err(
            "usage: riskmerge-msggen [--tree DIR]... [--package NAME=DIR]... [--rust]".into(),
        );
    }
    Ok((sources, rust))
}

fn run(args: &[String]) -> Result<String, String> {
    let (sources, rust) = parse_args(args)?;
    let mut set = MessageSet::new();
    for source in &sources {
        match source {
            Source::Tree(dir) => set.load_tree(dir).map(drop),
            Source::Package(name, dir) => set.load_package(name, dir).map(drop),
        }
        .map_err(|e| e.to_string())?;
    }
    set.resolve().map_err(|e| e.to_string())?;
    if rust {
        return generate_rust(&set).map_err(|e| e.to_string());
    }
    let mut out = String::new();
    for spec in set.iter() {
        let t = &spec.type_ref;
        let missing = || format!("{t}: unresolved dependency");
        let hash = rihs01(&set, t).ok_or_else(missing)?;
        let schema = ros2msg_text(&set, t).ok_or_else(missing)?;
        out.push_str(&format!(
            "{{\"type_name\": {}, \"type_hash\": {}, \"schema_text\": {}}}\n",
            json_string(&t.full_name()),
            json_string(&hash),
            json_string(&schema)
        ));
    }
    Ok(out)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("riskmerge-msggen: {e}");
            ExitCode::FAILURE
        }
    }
}

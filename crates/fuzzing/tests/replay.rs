//! Every committed fuzz input replays through its target's body on the stable toolchain:
//! the seeds of `fuzz/corpus/<target>/` and the crash inputs of `fuzz/artifacts/<target>/`
//! (kept after their fix as regression tests). A panic names the file.

use std::path::{Path, PathBuf};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

fn inputs(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = match std::fs::read_dir(dir) {
        Ok(it) => it
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file())
            .collect(),
        Err(_) => Vec::new(),
    };
    out.sort();
    out
}

fn replay(target: &str, body: fn(&[u8]), dir: &Path) -> usize {
    let files = inputs(dir);
    for f in &files {
        let data = std::fs::read(f).unwrap();
        if std::panic::catch_unwind(|| body(&data)).is_err() {
            panic!("{target}: {} fails its target's checks", f.display());
        }
    }
    files.len()
}

#[test]
fn every_corpus_seed_and_crash_artifact_replays() {
    let fuzz = fuzz_dir();
    for (target, body) in riskmerge_fuzzing::TARGETS {
        let seeds = replay(target, body, &fuzz.join("corpus").join(target));
        // Every target has committed seeds (an empty corpus would test nothing).
        assert!(
            seeds >= 3,
            "{target}: only {seeds} seed(s) in fuzz/corpus/{target}"
        );
        replay(target, body, &fuzz.join("artifacts").join(target));
    }
}

#[test]
fn every_target_is_built_by_the_fuzz_package() {
    let manifest = std::fs::read_to_string(fuzz_dir().join("Cargo.toml")).unwrap();
    for (target, _) in riskmerge_fuzzing::TARGETS {
        assert!(
            manifest.contains(&format!("name = \"{target}\"")),
            "fuzz/Cargo.toml has no [[bin]] {target}"
        );
        let body =
            std::fs::read_to_string(fuzz_dir().join(format!("fuzz_targets/{target}.rs"))).unwrap();
        assert!(
            body.contains(&format!("riskmerge_fuzzing::{target}::run")),
            "{target}"
        );
    }
}

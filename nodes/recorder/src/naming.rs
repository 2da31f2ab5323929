//! Where a new bag goes: `riskmerge_YYYYmmdd_HHMMSS` (UTC) under the output directory, as a
//! directory `<name>/<name>_0.mcap` (+ `metadata.yaml` at the end) or a file `<name>.mcap`.
//! The wall clock is used only for this name, never for logic.

use std::path::{Path, PathBuf};

use crate::config::OutputForm;

/// `riskmerge_YYYYmmdd_HHMMSS` for `unix_secs` seconds since the epoch (UTC).
pub fn bag_name(unix_secs: u64) -> String {
    let days = i64::try_from(unix_secs / 86_400).unwrap_or(0);
    let rem = unix_secs % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "riskmerge_{y:04}{m:02}{d:02}_{:02}{:02}{:02}",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

/// `YYYY-mm-dd HH:MM:SS.nnnnnnnnn` (UTC) of `ns` nanoseconds since the epoch.
pub fn utc_text(ns: u64) -> String {
    let secs = ns / 1_000_000_000;
    let days = i64::try_from(secs / 86_400).unwrap_or(0);
    let rem = secs % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}.{:09}",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60,
        ns % 1_000_000_000
    )
}

/// Proleptic Gregorian date of a day count since 1970-01-01 (H. Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

/// The bag's root (what `bag info` is given) and the MCAP file to write.
pub fn output_paths(dir: &Path, name: &str, form: OutputForm) -> (PathBuf, PathBuf) {
    match form {
        OutputForm::File => {
            let f = dir.join(format!("{name}.mcap"));
            (f.clone(), f)
        }
        OutputForm::Directory => {
            let root = dir.join(name);
            let f = root.join(format!("{name}_0.mcap"));
            (root, f)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_from_known_instants() {
        // 2000-02-29 12:34:56 UTC = 951827696 (leap day); epoch; 2026-12-14 18:33:09 UTC.
        assert_eq!(bag_name(951_827_696), "riskmerge_20000229_123456");
        assert_eq!(bag_name(0), "riskmerge_19700101_000000");
        assert_eq!(bag_name(1_797_273_189), "riskmerge_20261214_183309");
        assert_eq!(
            utc_text(951_827_696_000_000_042),
            "2000-02-29 12:34:56.000000042"
        );
    }

    #[test]
    fn paths_per_form() {
        let (r, f) = output_paths(Path::new("bags"), "b", OutputForm::Directory);
        assert_eq!(r, Path::new("bags/b"));
        assert_eq!(f, Path::new("bags/b/b_0.mcap"));
        let (r, f) = output_paths(Path::new("bags"), "b", OutputForm::File);
        assert_eq!(
            (r.as_path(), f.as_path()),
            (Path::new("bags/b.mcap"), Path::new("bags/b.mcap"))
        );
    }
}

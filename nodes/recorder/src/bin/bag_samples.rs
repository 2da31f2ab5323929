//! `riskmerge-bag-samples OUT [--form file|directory] [--seeds N]`: writes a bag holding
//! `N` (default 3) sample messages (`riskmerge_msgs::samples`) of every generated type, one
//! topic per type (`/samples/<pkg>/<Type>`), for the Python decoders in
//! `tests/python/test_bags.py`. Prints `{"bag": PATH, "counts": {topic: n}}`.
//!
//! Exit status: 0 written, 1 write failure, 2 bad arguments.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, TypeVisitor, to_cdr, visit_all_types};
use riskmerge_recorder::metadata::metadata_yaml;
use riskmerge_recorder::naming::output_paths;
use riskmerge_recorder::qos::HISTORY_UNKNOWN;
use riskmerge_recorder::{BagWriter, ChannelSpec, OfferedQos, OutputForm, WriterOptions};

struct Collect {
    seeds: u32,
    out: Vec<(String, &'static str, Vec<u8>)>,
}

impl TypeVisitor for Collect {
    fn visit<T: RosMessage + Sample>(&mut self) {
        for k in 0..self.seeds {
            let topic = format!("/samples/{}/{}", T::package(), T::name());
            self.out.push((topic, T::TYPE_NAME, to_cdr(&T::sample(k))));
        }
    }
}

fn parse(args: &[String]) -> Result<(PathBuf, OutputForm, u32), String> {
    let mut out = None;
    let mut form = OutputForm::File;
    let mut seeds = 3;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--form" => {
                form = match it.next().map(String::as_str) {
                    Some("file") => OutputForm::File,
                    Some("directory") => OutputForm::Directory,
                    other => return Err(format!("--form: {other:?}: file or directory")),
                }
            }
            "--seeds" => {
                let v = it.next().ok_or("--seeds needs a value")?;
                seeds = v
                    .parse()
                    .map_err(|_| format!("--seeds: {v:?} is not a count"))?;
            }
            p if out.is_none() && !p.starts_with("--") => out = Some(PathBuf::from(p)),
            other => return Err(format!("unexpected argument {other}")),
        }
    }
    let out = out.ok_or("usage: riskmerge-bag-samples OUT [--form file|directory] [--seeds N]")?;
    Ok((out, form, seeds))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (out, form, seeds) = match parse(&args) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("riskmerge-bag-samples: {e}");
            return ExitCode::from(2);
        }
    };
    match write(&out, form, seeds) {
        Ok(line) => {
            println!("{line}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("riskmerge-bag-samples: {e}");
            ExitCode::from(1)
        }
    }
}

fn write(out: &std::path::Path, form: OutputForm, seeds: u32) -> Result<String, String> {
    let name = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or("OUT needs a file name")?;
    let dir = out.parent().unwrap_or(std::path::Path::new("."));
    let (root, file) = output_paths(dir, &name, form);
    if let Some(p) = file.parent() {
        std::fs::create_dir_all(p).map_err(|e| format!("{}: {e}", p.display()))?;
    }
    let mut c = Collect {
        seeds,
        out: Vec::new(),
    };
    visit_all_types(&mut c);
    let options = WriterOptions {
        chunk_interval: Duration::from_millis(10),
        ..WriterOptions::default()
    };
    let mut w = BagWriter::create(&file, options).map_err(|e| e.to_string())?;
    let offer = OfferedQos {
        history: HISTORY_UNKNOWN,
        depth: 0,
        reliable: true,
        transient_local: false,
        deadline: None,
        lifespan: None,
        manual_liveliness: false,
        liveliness_lease: None,
    };
    let t0: u64 = 1_700_000_000_000_000_000;
    for (i, (topic, type_name, data)) in c.out.iter().enumerate() {
        let ch = w
            .add_channel(ChannelSpec {
                topic: topic.clone(),
                type_name: (*type_name).to_owned(),
                offers: vec![offer.clone()],
            })
            .map_err(|e| e.to_string())?;
        let t = t0 + i as u64 * 1_000_000;
        w.write(ch, t, t, data, t).map_err(|e| e.to_string())?;
    }
    let summary = w.finish().map_err(|e| e.to_string())?;
    if form == OutputForm::Directory {
        let fname = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let yaml = root.join(riskmerge_recorder::bag::METADATA_FILE);
        std::fs::write(&yaml, metadata_yaml(&summary, &fname))
            .map_err(|e| format!("{}: {e}", yaml.display()))?;
    }
    let counts: serde_json::Map<String, serde_json::Value> = summary
        .topics
        .iter()
        .map(|t| (t.topic.clone(), serde_json::Value::from(t.count)))
        .collect();
    Ok(serde_json::json!({"bag": root.display().to_string(), "counts": counts}).to_string())
}

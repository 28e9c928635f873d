//! Batch mode: many files, each independent, resampled in parallel into one output folder.
//!
//! Inputs are files or folders (searched recursively for `.gltf` and `.glb`); each output
//! keeps its input's path relative to the folder it was found in, and its container
//! (`.gltf` + `.bin` stays `.gltf` + `.bin`). A bad file does not stop the others: every
//! result is returned, in input order.

use std::path::{Path, PathBuf};

use std::collections::HashMap;

use rayon::prelude::*;

use crate::atomic::{self, Durability};
use crate::error::{Error, Result};
use crate::pipeline;
use crate::report::Report;

/// One file to do: where it comes from, where it goes, where its report goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Job {
    pub input: PathBuf,
    pub output: PathBuf,
    pub report: Option<PathBuf>,
}

fn is_gltf(path: &Path) -> bool {
    matches!(
        path.extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref(),
        Some("gltf" | "glb")
    )
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .map(|e| e.map(|e| e.path()).map_err(|err| Error::io(dir, err)))
        .collect::<Result<_>>()?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            walk(&path, out)?;
        } else if is_gltf(&path) {
            out.push(path);
        }
    }
    Ok(())
}

/// The jobs for `inputs` into `out_dir`, reports (if `report_dir`) as `NAME.report.json`.
pub fn plan(inputs: &[PathBuf], out_dir: &Path, report_dir: Option<&Path>) -> Result<Vec<Job>> {
    let mut jobs = Vec::new();
    for input in inputs {
        let (root, files) = if input.is_dir() {
            let mut files = Vec::new();
            walk(input, &mut files)?;
            (input.clone(), files)
        } else {
            let root = input.parent().map(Path::to_path_buf).unwrap_or_default();
            (root, vec![input.clone()])
        };
        for file in files {
            let relative = file.strip_prefix(&root).unwrap_or(&file).to_path_buf();
            let report = report_dir.map(|d| {
                let mut name = relative.clone().into_os_string();
                name.push(".report.json");
                d.join(name)
            });
            jobs.push(Job {
                input: file,
                output: out_dir.join(&relative),
                report,
            });
        }
    }
    let mut outputs: Vec<&PathBuf> = jobs.iter().map(|j| &j.output).collect();
    outputs.sort();
    if let Some(w) = outputs.windows(2).find(|w| w[0] == w[1]) {
        return Err(Error::request(format!(
            "two inputs would both be written to {}",
            w[0].display()
        )));
    }
    Ok(jobs)
}

/// Runs one job: resample, then write the output (and report) atomically.
pub fn run_job(job: &Job, options: &pipeline::Options) -> Result<Report> {
    if let Some(parent) = job.output.parent() {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    let resampled = pipeline::run(&job.input, &job.output, options)?;
    if let Some(parent) = job.report.as_deref().and_then(std::path::Path::parent) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    resampled.commit(job.report.as_deref())
}

/// Runs every job in parallel; `done` is called once per finished job (from any thread).
///
/// Synced ([`Durability::Synced`]), each file is synced before it is renamed into place as
/// in a single run, but the folders the files were renamed into are synced at the end, once
/// each, rather than once a file (most jobs share their folders); a job whose folder fails
/// to sync fails.
pub fn run_all(
    jobs: &[Job],
    options: &pipeline::Options,
    done: &(dyn Fn(&Job, &Result<Report>) + Sync),
) -> Vec<Result<Report>> {
    let folders_at_end = options.durability == Durability::Synced;
    let mut job_options = options.clone();
    if folders_at_end {
        job_options.durability = Durability::FilesSynced;
    }
    let mut results: Vec<Result<Report>> = jobs
        .par_iter()
        .map(|job| {
            let result = run_job(job, &job_options);
            done(job, &result);
            result
        })
        .collect();
    if folders_at_end {
        let mut synced: HashMap<&Path, std::io::Result<()>> = HashMap::new();
        for (job, result) in jobs.iter().zip(&mut results) {
            if result.is_err() {
                continue;
            }
            for target in std::iter::once(job.output.as_path()).chain(job.report.as_deref()) {
                let folder = atomic::folder_of(target);
                let outcome = synced
                    .entry(folder)
                    .or_insert_with(|| atomic::sync_folder(folder));
                if let Err(e) = outcome {
                    *result = Err(atomic::folder_sync_error(target, e));
                    break;
                }
            }
        }
    }
    results
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plans_mirror_relative_paths_and_refuse_collisions() {
        let dir = std::env::temp_dir().join(format!("gltf-resample-plan-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("lib/sub")).unwrap();
        for f in ["lib/a.glb", "lib/sub/b.gltf", "lib/notes.txt"] {
            std::fs::write(dir.join(f), b"x").unwrap();
        }
        let jobs = plan(&[dir.join("lib")], &dir.join("out"), Some(&dir.join("rep"))).unwrap();
        assert_eq!(jobs.len(), 2);
        assert_eq!(jobs[0].output, dir.join("out/a.glb"));
        assert_eq!(jobs[1].output, dir.join("out/sub/b.gltf"));
        assert_eq!(
            jobs[1].report.as_deref(),
            Some(dir.join("rep/sub/b.gltf.report.json").as_path())
        );
        let twice = plan(
            &[dir.join("lib/a.glb"), dir.join("lib/a.glb")],
            &dir.join("out"),
            None,
        );
        assert!(twice.unwrap_err().to_string().contains("both be written"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

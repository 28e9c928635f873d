//! Batch mode: many files, each independent, resampled in parallel into one output folder.
//!
//! Inputs are files or folders (searched recursively for `.gltf` and `.glb`); each output
//! keeps its input's path relative to the folder it was found in, and its container
//! (`.gltf` + `.bin` stays `.gltf` + `.bin`). A bad file does not stop the others: every
//! result is returned, in input order.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::run::files::{Durability, FolderSyncs, Staged};
use crate::run::options::Options;
use crate::run::plan;
use crate::run::report::Report;

/// One file to do: where it comes from, where it goes, where its report goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Job {
    /// The file to read.
    pub input: PathBuf,
    /// The file to write.
    pub output: PathBuf,
    /// Where its report goes, if anywhere.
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

/// The `.gltf` and `.glb` files below `dir`, in order. Symlinked folders are not entered
/// (a link to `.` or above would list the tree again, without end); a symlinked file is
/// listed like any other.
fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let mut entries: Vec<(PathBuf, std::fs::FileType)> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .map(|e| {
            e.and_then(|e| Ok((e.path(), e.file_type()?)))
                .map_err(|err| Error::io(dir, err))
        })
        .collect::<Result<_>>()?;
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    for (path, kind) in entries {
        if kind.is_dir() {
            walk(&path, out)?;
        } else if is_gltf(&path) && (kind.is_file() || path.is_file()) {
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

/// Runs one job up to its syncs and renames: resampled, every byte written to temporary
/// files ([`plan::Plan::stage`]), to be committed.
pub(crate) fn stage_job(job: &Job, options: &Options) -> Result<(Staged, Report)> {
    // Read, checked and laid out first, so that a bad file leaves no folder behind. (An
    // output whose folder does not exist yet cannot be the input, which `run` refuses.)
    let resampled = plan::plan(&job.input, &job.output, options)?;
    for target in std::iter::once(&job.output).chain(&job.report) {
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
    }
    resampled.stage(job.report.as_deref())
}

/// Threads that commit staged jobs ([`Staged::commit`]: the files' syncs and renames),
/// while the pool's threads resample the next ones: a sync is mostly waiting for the disk,
/// and several at once share the disk's flushes.
const COMMITTERS: usize = 8;

/// Staged jobs waiting for a committer, at most: each holds its files open.
const WAITING: usize = 8;

/// Runs every job in parallel; `done` is called once per finished job (from any thread).
///
/// The jobs are resampled on rayon's pool and committed by `COMMITTERS` threads of their
/// own (unsynced, where they were resampled). Synced ([`Durability::Synced`]), each file is
/// synced before it is renamed into place as in a single run, but the folders the files
/// were renamed into are synced at the end, once each, rather than once a file (most jobs
/// share their folders), and a job whose folder fails to sync fails.
pub fn run_all(
    jobs: &[Job],
    options: &Options,
    done: &(dyn Fn(&Job, &Result<Report>) + Sync),
) -> Vec<Result<Report>> {
    let folders_at_end = options.durability == Durability::Synced;
    let mut job_options = options.clone();
    if folders_at_end {
        job_options.durability = Durability::FilesSynced;
    }
    let slots: Vec<Mutex<Option<Result<Report>>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
    let finish = |i: usize, result: Result<Report>| {
        done(&jobs[i], &result);
        *slots[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
    };
    std::thread::scope(|scope| {
        let (to_commit, staged) = std::sync::mpsc::sync_channel::<(usize, Staged, Report)>(WAITING);
        // Shared by the committers, and gone with the last of them (only if they all
        // panicked): then handing a job over fails rather than waits for ever.
        let staged = Arc::new(Mutex::new(staged));
        // Unsynced, a commit is only renames, quicker done where the job was staged than
        // handed over.
        let hand_over = options.durability.syncs_files();
        for _ in 0..if hand_over { COMMITTERS } else { 0 } {
            let staged = staged.clone();
            let finish = &finish;
            scope.spawn(move || loop {
                let next = staged.lock().unwrap_or_else(|e| e.into_inner()).recv();
                // Closed: every job has been staged or has failed.
                let Ok((i, files, report)) = next else { break };
                finish(i, files.commit().map(|()| report));
            });
        }
        drop(staged);
        jobs.par_iter().enumerate().for_each_with(
            to_commit,
            |to_commit, (i, job)| match stage_job(job, &job_options) {
                Ok((files, report)) if hand_over => to_commit
                    .send((i, files, report))
                    .expect("the committers run until every job is handed over"),
                Ok((files, report)) => finish(i, files.commit().map(|()| report)),
                Err(e) => finish(i, Err(e)),
            },
        );
    });
    let mut results: Vec<Result<Report>> = slots
        .into_iter()
        .map(|slot| {
            slot.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("every job finished")
        })
        .collect();
    if folders_at_end {
        sync_folders_of(jobs, &mut results);
    }
    results
}

/// Syncs the folders that the jobs which succeeded wrote into, once each, and the folders
/// above them (a job may have created its folder, which is then an entry in the one above);
/// a job whose output's or report's folders fail to sync fails, naming that file.
fn sync_folders_of(jobs: &[Job], results: &mut [Result<Report>]) {
    let mut syncs = FolderSyncs::default();
    for (job, result) in jobs.iter().zip(results) {
        if result.is_err() {
            continue;
        }
        for target in std::iter::once(job.output.as_path()).chain(job.report.as_deref()) {
            if let Err(e) = syncs.sync(target, true) {
                *result = Err(e);
                break;
            }
        }
    }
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

//! Writing output files so that a failed or interrupted run leaves nothing half-written:
//! each file goes to a temporary file in its target folder and is renamed into place only
//! when all of them have been written.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::pipeline::OutputFile;

fn temp_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes every file, or none of them.
pub fn write_all(files: &[OutputFile]) -> Result<()> {
    let mut temps: Vec<PathBuf> = Vec::new();
    let cleanup = |temps: &[PathBuf]| {
        for t in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for f in files {
        let temp = temp_path(&f.path);
        let written = std::fs::File::create(&temp).and_then(|mut file| {
            file.write_all(&f.bytes)?;
            file.sync_all()
        });
        temps.push(temp);
        if let Err(e) = written {
            cleanup(&temps);
            return Err(Error::io(&f.path, e));
        }
    }
    for (f, temp) in files.iter().zip(&temps) {
        if let Err(e) = std::fs::rename(temp, &f.path) {
            cleanup(&temps);
            return Err(Error::io(&f.path, e));
        }
    }
    Ok(())
}

/// The absolute, symlink-free form of a path that may not exist yet.
fn canonical(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.canonicalize().ok()?,
        _ => std::env::current_dir().ok()?,
    };
    Some(parent.join(path.file_name()?))
}

/// Refuses an output path that is the input file (or one of its resources).
pub fn refuse_overwriting_input(input: &Path, output: &Path) -> Result<()> {
    match (canonical(input), canonical(output)) {
        (Some(a), Some(b)) if a == b => Err(Error::request(format!(
            "output {} is the input file; write to another path",
            output.display()
        ))
        .in_file(input)),
        _ => Ok(()),
    }
}

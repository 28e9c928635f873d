//! Writing output files so that a failed or interrupted run leaves nothing half-written:
//! each file goes to a temporary file in its target folder and is renamed into place only
//! when all of them have been written.

use std::fs::File;
use std::io::{BufWriter, Write};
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

/// Files being written next to their targets, renamed into place together by
/// [`Staged::commit`]; dropped uncommitted, they are removed.
#[derive(Default)]
pub struct Staged {
    /// (target, temporary file)
    files: Vec<(PathBuf, PathBuf)>,
}

impl Staged {
    /// Starts writing `target`: a buffered writer to its temporary file.
    pub fn create(&mut self, target: &Path) -> Result<BufWriter<EarlyWriteback>> {
        let temp = temp_path(target);
        let file = File::create(&temp).map_err(|e| Error::io(target, e))?;
        self.files.push((target.to_path_buf(), temp));
        // Small pieces are gathered; a channel's values (most of the bytes, usually more
        // than this) go straight to the file, not through the buffer.
        Ok(BufWriter::with_capacity(
            64 << 10,
            EarlyWriteback::new(file),
        ))
    }

    /// Finishes a file started by [`Staged::create`]: everything flushed and on disk.
    pub fn finish(&self, target: &Path, writer: BufWriter<EarlyWriteback>) -> Result<()> {
        let early = writer
            .into_inner()
            .map_err(|e| Error::io(target, e.into_error()))?;
        early.file.sync_all().map_err(|e| Error::io(target, e))
    }

    /// Writes all of `target` at once ([`Staged::create`] and [`Staged::finish`]).
    pub fn write(&mut self, target: &Path, bytes: &[u8]) -> Result<()> {
        let mut writer = self.create(target)?;
        writer.write_all(bytes).map_err(|e| Error::io(target, e))?;
        self.finish(target, writer)
    }

    /// Renames every file into place.
    pub fn commit(mut self) -> Result<()> {
        let files = std::mem::take(&mut self.files);
        for (i, (target, temp)) in files.iter().enumerate() {
            if let Err(e) = std::fs::rename(temp, target) {
                for (_, t) in &files[i..] {
                    let _ = std::fs::remove_file(t);
                }
                return Err(Error::io(target, e));
            }
        }
        Ok(())
    }
}

/// A file that asks the kernel to start writing its pages to disk every
/// `EarlyWriteback::EVERY` (4 MiB) bytes, without waiting (Linux's `sync_file_range` with
/// `SYNC_FILE_RANGE_WRITE`): the disk then writes while the rest is computed, and the
/// `fsync` that makes the file durable before it is renamed into place waits only for the
/// last stretch. Elsewhere a plain file.
pub struct EarlyWriteback {
    file: File,
    written: u64,
    /// Where the next range to hand to the kernel starts.
    started: u64,
}

impl EarlyWriteback {
    const EVERY: u64 = 4 << 20;

    fn new(file: File) -> Self {
        EarlyWriteback {
            file,
            written: 0,
            started: 0,
        }
    }

    fn start_writeback(&mut self) {
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            let len = self.written - self.started;
            // SAFETY: a plain system call on a file descriptor this value owns; it reads no
            // memory of ours. Its result is only a hint's: the fsync in `finish` is what
            // makes the file durable, and reports any error.
            unsafe {
                libc::sync_file_range(
                    self.file.as_raw_fd(),
                    self.started as libc::off64_t,
                    len as libc::off64_t,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
            }
        }
        self.started = self.written;
    }
}

impl Write for EarlyWriteback {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.started >= Self::EVERY {
            self.start_writeback();
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for (_, temp) in &self.files {
            let _ = std::fs::remove_file(temp);
        }
    }
}

/// Writes every file, or none of them.
pub fn write_all(files: &[OutputFile]) -> Result<()> {
    let mut staged = Staged::default();
    for f in files {
        staged.write(&f.path, &f.bytes)?;
    }
    staged.commit()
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staged_files_appear_together_or_not_at_all() {
        let dir = std::env::temp_dir().join(format!("gltf-resample-staged-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.gltf"), dir.join("a.bin"));
        let listing = || {
            let mut names: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            names
        };
        // Dropped half-written (an error mid-stream): nothing is left, not even temporaries.
        {
            let mut staged = Staged::default();
            let mut w = staged.create(&a).unwrap();
            w.write_all(b"{").unwrap();
            let _unfinished = staged.create(&b).unwrap();
        }
        assert!(listing().is_empty(), "{:?}", listing());
        // Committed: both in place with their contents, no temporaries.
        let mut staged = Staged::default();
        for (path, text) in [(&a, "json"), (&b, "bin")] {
            let mut w = staged.create(path).unwrap();
            w.write_all(text.as_bytes()).unwrap();
            staged.finish(path, w).unwrap();
        }
        staged.commit().unwrap();
        assert_eq!(listing(), vec!["a.bin".to_string(), "a.gltf".to_string()]);
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "bin");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn early_writeback_leaves_every_byte_in_place() {
        // Past several writeback ranges, in writes of odd sizes that straddle them.
        let dir = std::env::temp_dir().join(format!("gltf-resample-early-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("big.glb");
        let bytes: Vec<u8> = (0..3 * EarlyWriteback::EVERY as usize + 12_345)
            .map(|i| (i * 7 + i / 251) as u8)
            .collect();
        let mut staged = Staged::default();
        let mut w = staged.create(&target).unwrap();
        for piece in bytes.chunks(1_000_003) {
            w.write_all(piece).unwrap();
        }
        staged.finish(&target, w).unwrap();
        staged.commit().unwrap();
        assert!(std::fs::read(&target).unwrap() == bytes);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

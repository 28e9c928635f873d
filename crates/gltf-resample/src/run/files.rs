//! Writing output files so that a failed or interrupted run leaves nothing half-written:
//! each file goes to a temporary file in its target folder and is renamed into place only
//! when all of them have been written (and, unless told otherwise, [`Durability`], made
//! durable first).

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A file to write.
pub struct OutputFile {
    /// Where it goes.
    pub path: PathBuf,
    /// What it holds.
    pub bytes: Vec<u8>,
}

impl OutputFile {
    /// `value` as pretty-printed JSON with a final newline.
    pub fn json(path: &Path, value: &impl serde::Serialize) -> OutputFile {
        let mut bytes = serde_json::to_vec_pretty(value).expect("reports serialize");
        bytes.push(b'\n');
        OutputFile {
            path: path.to_path_buf(),
            bytes,
        }
    }
}

fn temp_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Whether files are made durable before they are renamed into place.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Durability {
    /// Synced as they are written and `fsync`ed before the rename, and their folders
    /// synced after it, so that a run that has finished leaves them on the disk: a crash or
    /// power loss after it loses nothing.
    #[default]
    Synced,
    /// [`Durability::Synced`] but for the folders, which the caller syncs with
    /// `FolderSyncs` once it has renamed many files into them (batch mode): one sync a
    /// folder instead of one a file. Until then a crash may bring back a previous file,
    /// never a partial one.
    FilesSynced,
    /// Left for the operating system to write back when it will (`--no-sync`), as most
    /// tools leave their outputs. Still atomic for every reader while the system runs, but
    /// a crash or power loss in the next half minute or so may leave a file empty or cut
    /// short, or the previous one in its place. The disk's flushes are skipped, which is
    /// most of what writing many small files costs.
    Unsynced,
}

impl Durability {
    /// Whether each file's data is synced before it is renamed into place.
    pub fn syncs_files(self) -> bool {
        self != Durability::Unsynced
    }
}

/// Files being written next to their targets, synced and renamed into place together by
/// [`Staged::commit`]; dropped uncommitted, they are removed.
#[derive(Default)]
pub struct Staged {
    /// (target, temporary file)
    files: Vec<(PathBuf, PathBuf)>,
    /// Files written whole ([`Staged::finish`]), each with its target, to be synced by
    /// [`Staged::commit`].
    finished: Vec<(PathBuf, SyncingFile)>,
    durability: Durability,
}

impl Staged {
    /// Files to be written with `durability` ([`Staged::default`]: synced).
    pub fn new(durability: Durability) -> Self {
        Staged {
            files: Vec::new(),
            finished: Vec::new(),
            durability,
        }
    }

    /// Starts writing `target`: a buffered writer to its temporary file.
    pub fn create(&mut self, target: &Path) -> Result<BufWriter<SyncingFile>> {
        let file = self.open(target)?;
        Ok(self.buffered(file))
    }

    /// [`Staged::create`] for a file that will hold `len` bytes, whose room is reserved on
    /// the disk first (Linux's `fallocate`): a disk too full for the output then fails the
    /// run before anything is computed, not at its end, and the file system allocates the
    /// file's blocks at once rather than a page at a time as the pages are written.
    pub fn create_sized(&mut self, target: &Path, len: u64) -> Result<BufWriter<SyncingFile>> {
        let file = self.open(target)?;
        reserve(&file, len)
            .map_err(|e| io_error_while(target, &format!("reserving {len} bytes for it"), &e))?;
        let mut writer = self.buffered(file);
        writer.get_mut().reserved = len;
        Ok(writer)
    }

    /// Creates `target`'s temporary file, to be removed unless committed.
    fn open(&mut self, target: &Path) -> Result<File> {
        let temp = temp_path(target);
        let file = File::create(&temp).map_err(|e| Error::io(target, e))?;
        self.files.push((target.to_path_buf(), temp));
        Ok(file)
    }

    fn buffered(&self, file: File) -> BufWriter<SyncingFile> {
        // Small pieces are gathered; a channel's values (most of the bytes, usually more
        // than this) go straight to the file, not through the buffer.
        BufWriter::with_capacity(64 << 10, SyncingFile::new(file, self.durability))
    }

    /// Finishes writing a file started by [`Staged::create`]: everything flushed, to be
    /// synced (unless [`Durability::Unsynced`]) by [`Staged::commit`], which a caller may
    /// then leave to another thread (batch mode does), since that is mostly waiting.
    pub fn finish(&mut self, target: &Path, writer: BufWriter<SyncingFile>) -> Result<()> {
        let file = writer
            .into_inner()
            .map_err(|e| Error::io(target, e.into_error()))?;
        self.finished.push((target.to_path_buf(), file));
        Ok(())
    }

    /// Writes all of `target` at once ([`Staged::create`] and [`Staged::finish`]).
    pub fn write(&mut self, target: &Path, bytes: &[u8]) -> Result<()> {
        let mut writer = self.create(target)?;
        writer.write_all(bytes).map_err(|e| Error::io(target, e))?;
        self.finish(target, writer)
    }

    /// Syncs every finished file (unless [`Durability::Unsynced`]), renames every file into
    /// place and, synced ([`Durability::Synced`]), then syncs the folders they are in,
    /// since a rename is a change to the folder, not to the file: without it, a crash could
    /// bring back the previous file after a run that had finished.
    pub fn commit(mut self) -> Result<()> {
        for (target, file) in std::mem::take(&mut self.finished) {
            file.finish().map_err(|e| Error::io(&target, e))?;
        }
        let files = std::mem::take(&mut self.files);
        for (i, (target, temp)) in files.iter().enumerate() {
            if let Err(e) = std::fs::rename(temp, target) {
                for (_, t) in &files[i..] {
                    let _ = std::fs::remove_file(t);
                }
                return Err(Error::io(target, e));
            }
        }
        if self.durability == Durability::Synced {
            let mut syncs = FolderSyncs::default();
            for (target, _) in &files {
                syncs.sync(target, false)?;
            }
        }
        Ok(())
    }
}

/// Folders synced so far, each with how its sync went: what makes the renames of files into
/// them durable, each folder synced once however many files went into it.
#[derive(Default)]
pub(crate) struct FolderSyncs<'a> {
    done: HashMap<&'a Path, std::io::Result<()>>,
}

impl<'a> FolderSyncs<'a> {
    /// Syncs the folder of `target` and, if `and_above`, every folder above it (a run that
    /// created a folder made it an entry in the one above), each folder once; an error
    /// names `target`.
    pub(crate) fn sync(&mut self, target: &'a Path, and_above: bool) -> Result<()> {
        let folders = folder_of(target).ancestors();
        for folder in folders.take(if and_above { usize::MAX } else { 1 }) {
            // (Above a relative path's first folder: the current one.)
            let folder = if folder.as_os_str().is_empty() {
                Path::new(".")
            } else {
                folder
            };
            let outcome = self
                .done
                .entry(folder)
                .or_insert_with(|| sync_folder(folder));
            if let Err(e) = outcome {
                return Err(io_error_while(target, "syncing its folder", e));
            }
        }
        Ok(())
    }
}

/// `e`, met on `target` while doing `what`: `error: TARGET: WHAT: E`.
fn io_error_while(target: &Path, what: &str, e: &std::io::Error) -> Error {
    Error::io(
        target,
        std::io::Error::new(e.kind(), format!("{what}: {e}")),
    )
}

/// The folder `target` is in (`.` for a bare file name).
fn folder_of(target: &Path) -> &Path {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// `fsync` on a folder, which makes the renames into it durable. Where the file system
/// cannot sync a folder (it refuses with EINVAL, as some do), there is nothing to wait for.
#[cfg(unix)]
fn sync_folder(folder: &Path) -> std::io::Result<()> {
    match File::open(folder)?.sync_all() {
        Err(e) if e.raw_os_error() == Some(libc::EINVAL) => Ok(()),
        done => done,
    }
}

#[cfg(not(unix))]
fn sync_folder(_: &Path) -> std::io::Result<()> {
    Ok(())
}

/// Reserves `len` bytes of disk for `file` without changing its length
/// (`FALLOC_FL_KEEP_SIZE`: the length grows as the file is written, so a file that ends up
/// shorter than reserved does not end in zeros). Fails only where writing would fail too
/// (no space, over a quota, over the largest file); where the file system cannot reserve
/// (some cannot), writing goes on without it.
#[cfg(target_os = "linux")]
fn reserve(file: &File, len: u64) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let Ok(len) = libc::off_t::try_from(len) else {
        return Ok(());
    };
    if len == 0 {
        return Ok(());
    }
    // SAFETY: a system call on the descriptor `file` owns, which outlives the call.
    let done = unsafe { libc::fallocate(file.as_raw_fd(), libc::FALLOC_FL_KEEP_SIZE, 0, len) };
    if done == 0 {
        return Ok(());
    }
    let e = std::io::Error::last_os_error();
    match e.raw_os_error() {
        Some(libc::ENOSPC | libc::EDQUOT | libc::EFBIG) => Err(e),
        _ => Ok(()),
    }
}

#[cfg(not(target_os = "linux"))]
fn reserve(_: &File, _: u64) -> std::io::Result<()> {
    Ok(())
}

/// A file whose data is made durable in the background while it is written: every 4 MiB,
/// a thread of its own calls `fdatasync` on it (one call at a time; a request made while
/// one runs is served by the next, which covers everything written by then).
///
/// Why a thread and not only a hint to start writing (Linux's `sync_file_range`, which this
/// replaced): what makes an `fsync` of a big file slow is mostly the disk's own flush of
/// its cache, which only a sync asks for, however long before the pages were handed to
/// it; issued as the file grows, it
/// overlaps the computing of what follows, and the final `fsync` in [`Staged::finish`]
/// waits only for the last stretch.
///
/// An error of a background sync fails the file in [`Staged::commit`]: once reported
/// it may not be reported again (the kernel may clear the pages' error state), so it is
/// kept, not dropped.
///
/// [`Durability::Unsynced`]: no sync at all, only the writes.
pub struct SyncingFile {
    file: File,
    durability: Durability,
    written: u64,
    /// `written` when a sync was last asked for.
    asked_at: u64,
    /// The length reserved for the file ([`Staged::create_sized`]; 0 if none), which it
    /// is written to exactly.
    reserved: u64,
    syncer: Option<Syncer>,
}

/// The background thread of a [`SyncingFile`], and how to ask it for a sync.
struct Syncer {
    ask: std::sync::mpsc::SyncSender<()>,
    thread: std::thread::JoinHandle<std::io::Result<()>>,
}

impl SyncingFile {
    const EVERY: u64 = 4 << 20;

    fn new(file: File, durability: Durability) -> Self {
        SyncingFile {
            file,
            durability,
            written: 0,
            asked_at: 0,
            reserved: 0,
            syncer: None,
        }
    }

    /// Asks the background thread (started at the first call, so that small files have
    /// none) for a sync. If it cannot be started, the final `fsync` does all the work.
    fn ask_for_sync(&mut self) {
        self.asked_at = self.written;
        if self.syncer.is_none() {
            let Ok(file) = self.file.try_clone() else {
                return;
            };
            // One request waiting besides the one being served: enough, since each sync
            // covers everything written before it starts.
            let (ask, asked) = std::sync::mpsc::sync_channel::<()>(1);
            let thread = std::thread::Builder::new()
                .name("output-sync".into())
                .spawn(move || {
                    for () in asked {
                        file.sync_data()?;
                    }
                    Ok(())
                });
            match thread {
                Ok(thread) => self.syncer = Some(Syncer { ask, thread }),
                Err(_) => return,
            }
        }
        if let Some(syncer) = &self.syncer {
            // Full: a sync is already waiting, and will cover these bytes too. Closed: the
            // thread stopped at an error, which `finish` reports.
            let _ = syncer.ask.try_send(());
        }
    }

    /// Stops the background thread and makes the whole file durable (`fsync`, unless
    /// [`Durability::Unsynced`]): the first error of either.
    fn finish(mut self) -> std::io::Result<()> {
        debug_assert!(
            self.reserved == 0 || self.written == self.reserved,
            "{} bytes written where {} were laid out",
            self.written,
            self.reserved
        );
        if let Some(Syncer { ask, thread }) = self.syncer.take() {
            drop(ask);
            thread.join().unwrap_or_else(|_| {
                Err(std::io::Error::other("the output's sync thread panicked"))
            })?;
        }
        if self.durability.syncs_files() {
            self.file.sync_all()
        } else {
            Ok(())
        }
    }
}

impl Write for SyncingFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.asked_at >= Self::EVERY && self.durability.syncs_files() {
            self.ask_for_sync();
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
pub(crate) fn refuse_overwriting_input(input: &Path, output: &Path) -> Result<()> {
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

    /// An empty folder of this test run's own, named `name`.
    fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gltf-resample-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn staged_files_appear_together_or_not_at_all() {
        let dir = scratch_dir("staged");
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
    fn folders_are_synced_once_each_and_a_failure_names_a_file_in_it() {
        assert_eq!(folder_of(Path::new("a.glb")), Path::new("."));
        assert_eq!(folder_of(Path::new("out/a.glb")), Path::new("out"));
        let dir = scratch_dir("folders");
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let (a, b, c) = (dir.join("a.glb"), dir.join("sub/b.glb"), dir.join("c.json"));
        let mut syncs = FolderSyncs::default();
        for target in [&a, &b, &c] {
            syncs.sync(target, false).unwrap();
        }
        assert_eq!(syncs.done.len(), 2, "one sync a folder");
        syncs.sync(&b, true).unwrap();
        assert!(
            syncs.done.contains_key(Path::new("/")),
            "and the folders above"
        );
        let gone = dir.join("gone/d.glb");
        let err = syncs.sync(&gone, false).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("gone/d.glb") && text.contains("syncing its folder"),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reserved_files_end_where_their_bytes_do_and_impossible_ones_fail_first() {
        let dir = scratch_dir("reserved");
        let target = dir.join("sized.glb");
        let bytes = vec![7u8; 100_000];
        let mut staged = Staged::default();
        let mut w = staged.create_sized(&target, bytes.len() as u64).unwrap();
        w.write_all(&bytes).unwrap();
        staged.finish(&target, w).unwrap();
        staged.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), bytes);
        // Room reserved and not yet written does not count in the length.
        let probe = File::create(dir.join("probe")).unwrap();
        reserve(&probe, 1 << 20).unwrap();
        assert_eq!(probe.metadata().unwrap().len(), 0);
        // More than any file may hold fails at once, naming the file, and leaves nothing,
        // where the file system reserves room at all (Linux's ext4, xfs, tmpfs, ...).
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            // SAFETY: a system call on the descriptor `probe` owns.
            let reserves =
                unsafe { libc::fallocate(probe.as_raw_fd(), libc::FALLOC_FL_KEEP_SIZE, 0, 4096) }
                    == 0;
            if reserves {
                let huge = dir.join("huge.glb");
                let mut staged = Staged::default();
                let err = staged
                    .create_sized(&huge, i64::MAX as u64)
                    .err()
                    .expect("refused");
                assert!(err.to_string().contains("huge.glb"), "{err}");
                drop(staged);
                let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
                assert_eq!(left.len(), 2, "{left:?}");
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn background_syncs_leave_every_byte_in_place_and_unsynced_files_have_none() {
        // Past several syncs, in writes of odd sizes that straddle them.
        let dir = scratch_dir("syncing");
        let target = dir.join("big.glb");
        let bytes: Vec<u8> = (0..3 * SyncingFile::EVERY as usize + 12_345)
            .map(|i| (i * 7 + i / 251) as u8)
            .collect();
        let mut staged = Staged::default();
        let mut w = staged.create(&target).unwrap();
        for piece in bytes.chunks(1_000_003) {
            w.write_all(piece).unwrap();
        }
        assert!(
            w.get_ref().syncer.is_some(),
            "past 4 MiB, the file is synced in the background"
        );
        staged.finish(&target, w).unwrap();
        staged.commit().unwrap();
        assert!(std::fs::read(&target).unwrap() == bytes);
        // Unsynced: the same bytes, and no sync along the way.
        let unsynced = dir.join("unsynced.glb");
        let mut staged = Staged::new(Durability::Unsynced);
        let mut w = staged.create(&unsynced).unwrap();
        for piece in bytes.chunks(1_000_003) {
            w.write_all(piece).unwrap();
        }
        assert!(w.get_ref().syncer.is_none(), "no background sync");
        staged.finish(&unsynced, w).unwrap();
        staged.commit().unwrap();
        assert!(std::fs::read(&unsynced).unwrap() == bytes);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

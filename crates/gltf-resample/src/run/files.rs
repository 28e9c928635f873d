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
        let mut bytes = crate::asset::json::to_vec_exact(value, true, 1);
        bytes.push(b'\n');
        OutputFile {
            path: path.to_path_buf(),
            bytes,
        }
    }
}

/// A fresh temporary name in `folder`: short (it fits wherever any file name fits) and
/// unpredictable, so that nothing planted under it beforehand can be in the way.
fn temp_name_in(folder: &Path) -> PathBuf {
    folder.join(format!(".gltf-resample-{:016x}.tmp", random_u64()))
}

/// 64 random bits from the system (`getrandom`), or, where it has none to give, from the
/// clock, the process and a counter, mixed.
fn random_u64() -> u64 {
    #[cfg(target_os = "linux")]
    {
        let mut bytes = [0u8; 8];
        // SAFETY: writes at most `bytes.len()` bytes into `bytes`, which outlives the call.
        let got = unsafe { libc::getrandom(bytes.as_mut_ptr().cast(), bytes.len(), 0) };
        if got == bytes.len() as isize {
            return u64::from_ne_bytes(bytes);
        }
    }
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    let count = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut rng =
        crate::rng::SplitMix64::new(nanos ^ (u64::from(std::process::id()) << 32) ^ count);
    rng.next_u64()
}

/// How a temporary file is named until it is renamed into place.
enum TempName {
    /// Nameless (Linux's `O_TMPFILE`): nothing in the folder until the commit links it, and
    /// nothing left behind if the process dies, however it dies.
    Anonymous,
    /// Created under this name with `O_EXCL` where the file system has no nameless files.
    Named(PathBuf),
}

/// Creates the temporary file for `target` in its folder: nameless where the file system
/// allows it, else under a fresh name that nothing else holds. Its permissions are what
/// `File::create` gives (0666 less the umask).
fn create_temp(target: &Path) -> std::io::Result<(File, TempName)> {
    let folder = folder_of(target);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        let anonymous = std::fs::OpenOptions::new()
            .write(true)
            .custom_flags(libc::O_TMPFILE)
            .mode(0o666)
            .open(folder);
        match anonymous {
            Ok(file) => return Ok((file, TempName::Anonymous)),
            // The file system cannot (EOPNOTSUPP, EISDIR on kernels without it, EINVAL):
            // a named file instead. Any other error is the folder's, and final.
            Err(e)
                if !matches!(
                    e.raw_os_error(),
                    Some(libc::EOPNOTSUPP | libc::EISDIR | libc::EINVAL)
                ) =>
            {
                return Err(e)
            }
            Err(_) => {}
        }
    }
    loop {
        let name = temp_name_in(folder);
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            options.custom_flags(libc::O_NOFOLLOW).mode(0o666);
        }
        match options.open(&name) {
            Ok(file) => {
                temporaries::add(&name);
                return Ok((file, TempName::Named(name)));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Gives the nameless file `file` the fresh name it is renamed into place from, in
/// `target`'s folder (Linux: `linkat` through `/proc/self/fd`).
#[cfg(target_os = "linux")]
fn link_anonymous(file: &File, target: &Path) -> std::io::Result<PathBuf> {
    use std::os::fd::AsRawFd;
    use std::os::unix::ffi::OsStrExt;
    let from = std::ffi::CString::new(format!("/proc/self/fd/{}", file.as_raw_fd()))
        .expect("no NUL in a number");
    loop {
        let name = temp_name_in(folder_of(target));
        let to = std::ffi::CString::new(name.as_os_str().as_bytes())
            .map_err(|_| std::io::Error::from(std::io::ErrorKind::InvalidInput))?;
        // Registered first, under the registry's lock, so that an interrupted run that
        // removes its temporaries cannot miss this one.
        let done = temporaries::while_held(|names| {
            // SAFETY: two NUL-terminated paths that outlive the call.
            let linked = unsafe {
                libc::linkat(
                    libc::AT_FDCWD,
                    from.as_ptr(),
                    libc::AT_FDCWD,
                    to.as_ptr(),
                    libc::AT_SYMLINK_FOLLOW,
                )
            };
            if linked == 0 {
                names.push(name.clone());
                Ok(true)
            } else {
                let e = std::io::Error::last_os_error();
                if e.kind() == std::io::ErrorKind::AlreadyExists {
                    Ok(false)
                } else {
                    Err(e)
                }
            }
        })?;
        if done {
            return Ok(name);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn link_anonymous(_: &File, _: &Path) -> std::io::Result<PathBuf> {
    unreachable!("nameless files are made on Linux only")
}

/// The names of the temporary files that exist now, for removing them when the process is
/// interrupted ([`remove_temporary_files`]). Every name is added, and every rename or
/// removal of one done, under the list's lock.
mod temporaries {
    use std::path::{Path, PathBuf};
    use std::sync::{Mutex, MutexGuard};

    static NAMES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

    pub(super) fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
        NAMES.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Runs `f` on the list under its lock.
    pub(super) fn while_held<R>(f: impl FnOnce(&mut Vec<PathBuf>) -> R) -> R {
        f(&mut lock())
    }

    pub(super) fn add(name: &Path) {
        lock().push(name.to_path_buf());
    }

    /// Forgets `name` in `names`: it no longer names a temporary file.
    pub(super) fn forget_in(names: &mut Vec<PathBuf>, name: &Path) {
        if let Some(i) = names.iter().position(|n| n == name) {
            names.swap_remove(i);
        }
    }
}

/// Removes every temporary file this process holds under a name, and keeps any other from
/// being named or renamed into place from then on: for the thread that handles a signal,
/// just before the process exits (the command line does on SIGINT, SIGTERM and SIGHUP).
/// Nameless temporary files need nothing: they vanish with the process.
pub fn remove_temporary_files() {
    let mut names = temporaries::lock();
    for name in names.drain(..) {
        let _ = std::fs::remove_file(name);
    }
    // The lock stays held: a rename waiting for it waits until the process exits.
    std::mem::forget(names);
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
    /// Each file's target and the temporary file it is written to.
    files: Vec<(PathBuf, TempName)>,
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
        let (file, name) = create_temp(target).map_err(|e| Error::io(target, e))?;
        self.files.push((target.to_path_buf(), name));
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

    /// [`Staged::write`] of `value` as pretty-printed JSON with a final newline (as
    /// [`OutputFile::json`] makes it), written as it is made: a text of any size is never
    /// held whole.
    pub(crate) fn write_json(
        &mut self,
        target: &Path,
        value: &impl serde::Serialize,
    ) -> Result<()> {
        let len = crate::asset::json::text_len(value, true) + 1;
        let mut writer = self.create_sized(target, len as u64)?;
        crate::asset::json::write_text(value, true, &mut writer)
            .and_then(|()| writer.write_all(b"\n"))
            .map_err(|e| Error::io(target, e))?;
        self.finish(target, writer)
    }

    /// Syncs every finished file (unless [`Durability::Unsynced`]) and renames every file
    /// into place, holding a lock on each of their folders meanwhile (so that two runs
    /// writing the same files do not mix: one's renames all come after the other's); synced
    /// ([`Durability::Synced`]), then syncs the folders, since a rename is a change to the
    /// folder, not to the file: without it, a crash could bring back the previous file
    /// after a run that had finished. On an error no file is renamed into place but those
    /// renamed before it, and no temporary file is left.
    pub fn commit(mut self) -> Result<()> {
        let mut synced = Vec::new();
        for (target, file) in std::mem::take(&mut self.finished) {
            let file = file.finish().map_err(|e| Error::io(&target, e))?;
            synced.push((target, file));
        }
        let _locks = lock_folders(self.files.iter().map(|(target, _)| target.as_path()))?;
        // Every nameless file named first, so that no rename waits on a failure to name
        // another. Named, it is a temporary like the others: removed on drop.
        for (target, temp) in &mut self.files {
            if let TempName::Anonymous = temp {
                let file = synced
                    .iter()
                    .find(|(t, _)| t == target)
                    .map(|(_, file)| file)
                    .ok_or_else(|| std::io::Error::other("written but never finished"));
                let name = file.and_then(|file| link_anonymous(file, target));
                *temp = TempName::Named(name.map_err(|e| Error::io(target, e))?);
            }
        }
        let mut renamed = Vec::with_capacity(self.files.len());
        let mut pending = std::mem::take(&mut self.files).into_iter();
        while let Some((target, temp)) = pending.next() {
            let TempName::Named(name) = &temp else {
                unreachable!("every file was named above")
            };
            let moved = temporaries::while_held(|names| {
                let moved = std::fs::rename(name, &target);
                if moved.is_ok() {
                    temporaries::forget_in(names, name);
                }
                moved
            });
            if let Err(e) = moved {
                // This one and those after it stay temporaries, removed on drop.
                let error = Error::io(&target, e);
                self.files = std::iter::once((target, temp)).chain(pending).collect();
                return Err(error);
            }
            renamed.push(target);
        }
        if self.durability == Durability::Synced {
            let mut syncs = FolderSyncs::default();
            for target in &renamed {
                syncs.sync(target, false)?;
            }
        }
        Ok(())
    }
}

/// Locks (an exclusive advisory lock, `flock`) the folders of `targets`, each once, in one
/// order for every run, so that two runs committing into the same folders take turns;
/// released when the returned files are dropped.
fn lock_folders<'a>(targets: impl Iterator<Item = &'a Path>) -> Result<Vec<File>> {
    let mut folders: Vec<(PathBuf, &Path)> = targets
        .map(|t| {
            (
                canonical(folder_of(t)).unwrap_or_else(|| folder_of(t).to_path_buf()),
                t,
            )
        })
        .collect();
    folders.sort();
    folders.dedup_by(|a, b| a.0 == b.0);
    let mut locks = Vec::with_capacity(folders.len());
    for (folder, target) in folders {
        let dir =
            File::open(&folder).map_err(|e| io_error_while(target, "locking its folder", &e))?;
        #[cfg(unix)]
        {
            use std::os::fd::AsRawFd;
            // SAFETY: a system call on the descriptor `dir` owns, which outlives the call.
            if unsafe { libc::flock(dir.as_raw_fd(), libc::LOCK_EX) } != 0 {
                let e = std::io::Error::last_os_error();
                // A file system without locks: committed unlocked, as before locks existed.
                if e.raw_os_error() != Some(libc::ENOLCK)
                    && e.raw_os_error() != Some(libc::EOPNOTSUPP)
                {
                    return Err(io_error_while(target, "locking its folder", &e));
                }
            }
        }
        locks.push(dir);
    }
    Ok(locks)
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
    /// [`Durability::Unsynced`]): the first error of either, or the file.
    fn finish(mut self) -> std::io::Result<File> {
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
            self.file.sync_all()?;
        }
        Ok(self.file)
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
        temporaries::while_held(|names| {
            for (_, temp) in &self.files {
                if let TempName::Named(name) = temp {
                    let _ = std::fs::remove_file(name);
                    temporaries::forget_in(names, name);
                }
            }
        });
    }
}

/// Writes every file, or none of them. None may be one of `inputs` (the files the command
/// read), nor two the same file, nor an existing file that is not a regular one
/// (`check_outputs`).
pub fn write_all(files: &[OutputFile], inputs: &[&Path]) -> Result<()> {
    let targets: Vec<&Path> = files.iter().map(|f| f.path.as_path()).collect();
    check_outputs(inputs, &targets)?;
    let mut staged = Staged::default();
    for f in files {
        staged.write(&f.path, &f.bytes)?;
    }
    staged.commit()
}

/// A file as the system knows it: its absolute, symlink-free path (where its folder
/// exists) and, if it exists, its device and inode (which a hard link shares).
struct Identity {
    path: Option<PathBuf>,
    inode: Option<(u64, u64)>,
}

impl Identity {
    fn of(path: &Path) -> Identity {
        #[cfg(unix)]
        let inode = {
            use std::os::unix::fs::MetadataExt;
            std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
        };
        #[cfg(not(unix))]
        let inode = None;
        Identity {
            path: canonical(path),
            inode,
        }
    }

    fn is(&self, other: &Identity) -> bool {
        let same_path = matches!((&self.path, &other.path), (Some(a), Some(b)) if a == b);
        let same_inode = matches!((self.inode, other.inode), (Some(a), Some(b)) if a == b);
        same_path || same_inode
    }
}

/// Checks every output of a run before anything is written: refused, with an error naming
/// it, if it is one of `inputs` (the input file first, then every file it reads), if two outputs
/// are the same file, or if it exists and is not a regular file (a folder, a device, a
/// FIFO, a socket, or a symlink to one), which is never replaced.
pub(crate) fn check_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<()> {
    let inputs: Vec<(&Path, Identity)> = inputs.iter().map(|p| (*p, Identity::of(p))).collect();
    let mut seen: Vec<(&Path, Identity)> = Vec::with_capacity(outputs.len());
    for &out in outputs {
        let id = Identity::of(out);
        if let Some(k) = inputs.iter().position(|(_, i)| i.is(&id)) {
            return Err(Error::request(if k == 0 {
                format!(
                    "output {} is the input file; write to another path",
                    out.display()
                )
            } else {
                format!(
                    "output {} is {}, a file the input reads; write to another path",
                    out.display(),
                    inputs[k].0.display()
                )
            }));
        }
        if let Some((first, _)) = seen.iter().find(|(_, s)| s.is(&id)) {
            return Err(Error::request(format!(
                "{} and {} are the same file: each output needs a path of its own",
                first.display(),
                out.display()
            )));
        }
        if let Ok(meta) = std::fs::metadata(out) {
            if !meta.is_file() {
                return Err(Error::request(format!(
                    "{} exists and is not a regular file (a folder, device, FIFO or socket), \
                     which is never replaced",
                    out.display()
                )));
            }
        }
        seen.push((out, id));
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

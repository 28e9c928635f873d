//! Files mapped into memory, and what to say if one is cut short while it is mapped.
//!
//! A mapped file that another program truncates makes every later read of the lost pages
//! raise SIGBUS, which would end the process with no word. Each mapping is registered here
//! with the line to print, so that a SIGBUS handler (the command line installs one) can
//! find the file an address belongs to ([`truncated_file_message`]) and print one `error:`
//! line before it exits. Registering costs a few atomic stores a file; reading the mapping
//! costs nothing more.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicUsize, Ordering};

/// Mappings registered at once, at most; more are mapped all the same, unregistered (a
/// SIGBUS in them gets the general message).
const SLOTS: usize = 64;
/// The longest message kept, in bytes.
const MESSAGE: usize = 480;

struct Slot {
    used: AtomicBool,
    start: AtomicUsize,
    len: AtomicUsize,
    message_len: AtomicUsize,
    message: [AtomicU8; MESSAGE],
}

#[allow(clippy::declare_interior_mutable_const)]
const EMPTY: Slot = Slot {
    used: AtomicBool::new(false),
    start: AtomicUsize::new(0),
    len: AtomicUsize::new(0),
    message_len: AtomicUsize::new(0),
    message: [const { AtomicU8::new(0) }; MESSAGE],
};

static MAPPINGS: [Slot; SLOTS] = [EMPTY; SLOTS];

/// A read-only private mapping of a whole file, registered while it lives.
pub(crate) struct Mapped {
    map: memmap2::Mmap,
    slot: Option<usize>,
}

impl Mapped {
    /// Registers `map`, the bytes of the file at `path`.
    pub(crate) fn new(map: memmap2::Mmap, path: &Path) -> Mapped {
        let slot = MAPPINGS.iter().position(|s| {
            s.used
                .compare_exchange(false, true, Ordering::AcqRel, Ordering::Acquire)
                .is_ok()
        });
        if let Some(i) = slot {
            let s = &MAPPINGS[i];
            let text = format!(
                "error: {}: the file was cut short while it was being read (another program \
                 truncated it); nothing was written\n",
                crate::error::printable(&path.display().to_string())
            );
            let bytes = &text.as_bytes()[..text.len().min(MESSAGE)];
            for (to, &b) in s.message.iter().zip(bytes) {
                to.store(b, Ordering::Relaxed);
            }
            s.message_len.store(bytes.len(), Ordering::Relaxed);
            s.len.store(map.len(), Ordering::Relaxed);
            s.start.store(map.as_ptr() as usize, Ordering::Release);
        }
        Mapped { map, slot }
    }
}

impl std::ops::Deref for Mapped {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        &self.map
    }
}

impl Drop for Mapped {
    fn drop(&mut self) {
        if let Some(i) = self.slot {
            let s = &MAPPINGS[i];
            s.start.store(0, Ordering::Release);
            s.used.store(false, Ordering::Release);
        }
    }
}

/// The `error:` line for a SIGBUS at `address`, copied into `out` (its length returned):
/// the one of the mapped file that holds the address, or a general one. Uses only atomic
/// loads and copies, so a signal handler may call it.
pub fn truncated_file_message(address: usize, out: &mut [u8; 512]) -> usize {
    for s in &MAPPINGS {
        let start = s.start.load(Ordering::Acquire);
        if start != 0 && address >= start && address - start < s.len.load(Ordering::Relaxed) {
            let len = s.message_len.load(Ordering::Relaxed).min(out.len());
            for (to, from) in out.iter_mut().zip(&s.message).take(len) {
                *to = from.load(Ordering::Relaxed);
            }
            return len;
        }
    }
    let general = b"error: an input file was cut short while it was being read (another program \
truncated it); nothing was written\n";
    out[..general.len()].copy_from_slice(general);
    general.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mapping_is_found_by_its_addresses_and_forgotten_when_dropped() {
        let path =
            std::env::temp_dir().join(format!("gltf-resample-mapped-{}", std::process::id()));
        std::fs::write(&path, vec![1u8; 10_000]).unwrap();
        let file = std::fs::File::open(&path).unwrap();
        // SAFETY: read-only and private; this test alone uses the file.
        let map = unsafe { memmap2::Mmap::map(&file) }.unwrap();
        let mapped = Mapped::new(map, &path);
        let inside = mapped.as_ptr() as usize + 9_999;
        let mut out = [0u8; 512];
        let len = truncated_file_message(inside, &mut out);
        let text = std::str::from_utf8(&out[..len]).unwrap();
        assert!(
            text.starts_with("error: ") && text.contains(&*path.to_string_lossy()),
            "{text}"
        );
        assert!(
            text.ends_with('\n') && text.matches('\n').count() == 1,
            "{text}"
        );
        let past = mapped.as_ptr() as usize + 10_000 + 4096;
        let len = truncated_file_message(past, &mut out);
        assert!(!std::str::from_utf8(&out[..len])
            .unwrap()
            .contains(&*path.to_string_lossy()));
        drop(mapped);
        let len = truncated_file_message(inside, &mut out);
        assert!(!std::str::from_utf8(&out[..len])
            .unwrap()
            .contains(&*path.to_string_lossy()));
        std::fs::remove_file(&path).unwrap();
    }
}

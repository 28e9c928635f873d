//! What the command does when a signal ends it: SIGINT, SIGTERM and SIGHUP remove the
//! temporary files the run holds and exit 130, 143 or 129 with one `error:` line; SIGBUS
//! (an input mapped into memory was cut short by another program) prints one `error:` line
//! naming the file and exits 1. Outputs are nameless until they are committed, so a run
//! that is killed outright leaves nothing behind either.

/// The signals that ask the process to end, and their names.
const ENDING: [(libc::c_int, &str); 3] = [
    (libc::SIGINT, "SIGINT"),
    (libc::SIGTERM, "SIGTERM"),
    (libc::SIGHUP, "SIGHUP"),
];

/// Installs the handling. Call first thing in `main`, before any thread starts: the ending
/// signals are blocked in every thread (threads inherit the mask) and taken by a thread of
/// their own with `sigwait`, where removing files and printing are safe.
pub(crate) fn install() {
    #[cfg(target_os = "linux")]
    {
        take_ending_signals();
        // SAFETY: `action` is zeroed (a valid empty sigaction) and then filled in; the
        // handler only makes async-signal-safe calls.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_bus_error as *const () as usize;
            action.sa_flags = libc::SA_SIGINFO;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(libc::SIGBUS, &action, std::ptr::null_mut());
        }
    }
}

/// Blocks the ending signals in this thread (and so in every thread started after it) and
/// starts the thread that waits for them.
#[cfg(target_os = "linux")]
fn take_ending_signals() {
    // SAFETY: a sigset_t of zeros is a valid value to hand sigemptyset, which initializes it.
    let mut set: libc::sigset_t = unsafe { std::mem::zeroed() };
    // SAFETY: `set` is a local signal set; these calls only fill it in and change this
    // thread's signal mask.
    let blocked = unsafe {
        libc::sigemptyset(&mut set);
        for (signal, _) in ENDING {
            libc::sigaddset(&mut set, signal);
        }
        libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) == 0
    };
    if !blocked {
        return;
    }
    let waiting = std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || loop {
            let mut signal: libc::c_int = 0;
            // SAFETY: `set` was initialized above and `signal` is a local.
            if unsafe { libc::sigwait(&set, &mut signal) } != 0 {
                continue;
            }
            gltf_resample::remove_temporary_files();
            let name = ENDING
                .iter()
                .find(|(s, _)| *s == signal)
                .map_or("a signal", |(_, n)| n);
            eprintln!("error: interrupted by {name}: the outputs were not written");
            // SAFETY: ends the process at once; the temporaries are gone and the outputs
            // untouched, and no other thread may name or rename one now.
            unsafe { libc::_exit(128 + signal) };
        });
    if waiting.is_err() {
        // No thread to take them: their default action again.
        // SAFETY: changes this thread's signal mask back.
        unsafe { libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut()) };
    }
}

/// SIGBUS: a mapped input lost pages the run then read. Only async-signal-safe calls: the
/// library's lookup (atomic loads), `write`, `pause` and `_exit`.
#[cfg(target_os = "linux")]
extern "C" fn on_bus_error(_: libc::c_int, info: *mut libc::siginfo_t, _: *mut libc::c_void) {
    // Several threads may read the lost pages at once: the first says so and ends the
    // process, the others wait for that.
    static REPORTING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if REPORTING.swap(true, std::sync::atomic::Ordering::AcqRel) {
        loop {
            // SAFETY: pause only waits for a signal; async-signal-safe.
            unsafe { libc::pause() };
        }
    }
    let mut line = [0u8; 512];
    // SAFETY: the kernel hands a valid siginfo_t to an SA_SIGINFO handler.
    let address = unsafe { (*info).si_addr() } as usize;
    let len = gltf_resample::truncated_file_message(address, &mut line);
    // SAFETY: writes `len` bytes of the local buffer to stderr, then ends the process.
    unsafe {
        libc::write(2, line.as_ptr().cast(), len);
        libc::_exit(1);
    }
}

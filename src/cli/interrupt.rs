//! Ctrl-C in `solve`, `sweep` and `paper`: the first SIGINT asks every running solve to stop
//! at its next iteration boundary ([`crate::solve::interrupt`]), so the command can keep what
//! it has and exit with status 130 (128 + SIGINT, as shells report it); a second SIGINT ends
//! the process at once.

/// The exit status of a command stopped by Ctrl-C.
pub const EXIT_INTERRUPTED: u8 = 130;

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    if crate::solve::interrupt::stop_requested() {
        // SAFETY: _exit is async-signal-safe.
        unsafe { libc::_exit(EXIT_INTERRUPTED.into()) };
    }
    crate::solve::interrupt::request_stop();
}

/// Installs the handler (a no-op off Unix, where Ctrl-C keeps its default).
pub fn install() {
    #[cfg(unix)]
    // SAFETY: the handler only performs an atomic store or _exit, both async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, on_sigint as *const () as libc::sighandler_t);
    }
}

/// Says on stderr that the command stopped on Ctrl-C and what it kept.
pub fn report(what_was_kept: &str) -> std::process::ExitCode {
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "stride: interrupted (Ctrl-C): stopped at an iteration boundary; {what_was_kept}"
    );
    std::process::ExitCode::from(EXIT_INTERRUPTED)
}

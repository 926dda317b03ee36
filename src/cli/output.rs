//! The commands' standard output and error messages, written fallibly: `println!` panics
//! (exit 101) when standard output is a closed pipe or a full device.
//!
//! * A closed pipe (`EPIPE`, e.g. `planfig check scenes | head -1`) is not an error: output
//!   stops silently and for good, the command finishes its work, and planfig exits with the
//!   status the command would have had anyway (so the status never depends on how much of the
//!   output a reader consumed).
//! * Any other write error (`/dev/full`, a failing disk) ends the command with
//!   `cannot write to standard output: ...` and exit status 2.
//! * Messages on standard error are best effort: a closed or failing standard error is
//!   ignored.

use std::fmt;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result};

/// Set once standard output turned out to be a closed pipe.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes one line to standard output (see the module documentation for errors).
pub fn line(args: fmt::Arguments<'_>) -> Result<()> {
    line_to(&mut io::stdout().lock(), args, &STDOUT_CLOSED)
}

/// Writes one line and flushes it to `w`; `closed` records and then silences a closed pipe.
pub fn line_to(w: &mut impl Write, args: fmt::Arguments<'_>, closed: &AtomicBool) -> Result<()> {
    if closed.load(Ordering::Relaxed) {
        return Ok(());
    }
    match w
        .write_fmt(args)
        .and_then(|()| w.write_all(b"\n"))
        .and_then(|()| w.flush())
    {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
            closed.store(true, Ordering::Relaxed);
            Ok(())
        }
        r => r.context("cannot write to standard output"),
    }
}

/// Writes one line to standard error, ignoring any failure to do so.
pub fn error_line(args: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that fails every write with `kind` and counts the attempts.
    struct Failing(io::ErrorKind, usize);

    impl Write for Failing {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            self.1 += 1;
            Err(io::Error::from(self.0))
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_closed_pipe_silences_output_without_an_error() {
        let closed = AtomicBool::new(false);
        let mut w = Failing(io::ErrorKind::BrokenPipe, 0);
        line_to(&mut w, format_args!("a"), &closed).unwrap();
        assert!(closed.load(Ordering::Relaxed));
        line_to(&mut w, format_args!("b"), &closed).unwrap();
        assert_eq!(w.1, 1, "nothing more is written after the pipe closed");
    }

    #[test]
    fn other_write_errors_are_reported() {
        let closed = AtomicBool::new(false);
        let mut w = Failing(io::ErrorKind::StorageFull, 0);
        let e = line_to(&mut w, format_args!("a"), &closed).unwrap_err();
        assert!(
            format!("{e:#}").starts_with("cannot write to standard output: "),
            "{e:#}"
        );
        assert!(!closed.load(Ordering::Relaxed));
    }

    #[test]
    fn a_working_writer_gets_the_line() {
        let closed = AtomicBool::new(false);
        let mut v = Vec::new();
        line_to(&mut v, format_args!("ok {}", 1), &closed).unwrap();
        assert_eq!(v, b"ok 1\n");
    }
}

//! Swapping the staging folder with the output folder.

use std::fs;
use std::io;
use std::path::Path;

use super::{OutputError, io_err};

/// Swaps two folders atomically.
#[cfg(target_os = "linux")]
pub(super) fn exchange(a: &Path, b: &Path) -> Result<(), OutputError> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let ca = CString::new(a.as_os_str().as_bytes())
        .map_err(|e| io_err("bad path", a)(io::Error::other(e)))?;
    let cb = CString::new(b.as_os_str().as_bytes())
        .map_err(|e| io_err("bad path", b)(io::Error::other(e)))?;
    // SAFETY: both are valid NUL-terminated paths; renameat2 does not retain them.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if rc == 0 {
        return Ok(());
    }
    let e = io::Error::last_os_error();
    // File systems without RENAME_EXCHANGE (EINVAL) fall back to two renames.
    if e.raw_os_error() == Some(libc::EINVAL) {
        return swap_by_rename(a, b);
    }
    Err(io_err("cannot swap the output into", b)(e))
}

#[cfg(not(target_os = "linux"))]
pub(super) fn exchange(a: &Path, b: &Path) -> Result<(), OutputError> {
    swap_by_rename(a, b)
}

/// Two renames through a temporary name: not atomic (a kill between them leaves the
/// previous output under the hidden name), used only where the exchange is unavailable.
fn swap_by_rename(staging: &Path, target: &Path) -> Result<(), OutputError> {
    // Not a `staging-` name: a killed run's previous output here is never removed as a leftover.
    let name = staging
        .file_name()
        .map(|n| n.to_string_lossy().replacen("-staging-", "-previous-", 1))
        .unwrap_or_else(|| "previous".into());
    let tmp = staging.with_file_name(name);
    fs::rename(target, &tmp).map_err(io_err("cannot move aside", target))?;
    fs::rename(staging, target).map_err(io_err("cannot move the output into", target))?;
    fs::rename(&tmp, staging).map_err(io_err("cannot rename", &tmp))?;
    Ok(())
}

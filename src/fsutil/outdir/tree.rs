//! The folder tree below `--out`: what must hold before it is replaced (one file system, no
//! mount point, folders whose owner and group this process can keep), the folders' metadata
//! to carry over, and the staging copy made of hard links.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use super::{OutputError, io_err};

/// A folder planfig keeps, with what it must keep of it.
#[derive(Debug, Clone, Copy)]
pub(super) struct FolderMeta {
    /// Permission bits with setuid, setgid and sticky.
    mode: u32,
    /// Owner.
    uid: u32,
    /// Group.
    gid: u32,
}

#[cfg(unix)]
impl FolderMeta {
    fn of(m: &fs::Metadata) -> FolderMeta {
        use std::os::unix::fs::MetadataExt;
        FolderMeta {
            mode: m.mode() & 0o7777,
            uid: m.uid(),
            gid: m.gid(),
        }
    }

    /// Gives `path` this owner, group and mode (owner first: changing it may clear setgid).
    pub(super) fn apply(&self, path: &Path) -> Result<(), OutputError> {
        use std::os::unix::fs::PermissionsExt;
        let m = fs::symlink_metadata(path).map_err(io_err("cannot inspect", path))?;
        let have = FolderMeta::of(&m);
        if (have.uid, have.gid) != (self.uid, self.gid) {
            std::os::unix::fs::lchown(path, Some(self.uid), Some(self.gid))
                .map_err(io_err("cannot keep the owner and group of", path))?;
        }
        fs::set_permissions(path, fs::Permissions::from_mode(self.mode))
            .map_err(io_err("cannot keep the mode of", path))
    }
}

#[cfg(not(unix))]
impl FolderMeta {
    fn of(_: &fs::Metadata) -> FolderMeta {
        FolderMeta {
            mode: 0,
            uid: 0,
            gid: 0,
        }
    }

    pub(super) fn apply(&self, _: &Path) -> Result<(), OutputError> {
        Ok(())
    }
}

/// Whether this process can give a folder it creates this owner and group: root can; any
/// other user only its own uid and one of its groups.
#[cfg(unix)]
fn can_keep(meta: &FolderMeta) -> bool {
    // SAFETY: geteuid, getegid and getgroups only read the process's credentials.
    unsafe {
        let euid = libc::geteuid();
        if euid == 0 {
            return true;
        }
        if meta.uid != euid {
            return false;
        }
        if meta.gid == libc::getegid() {
            return true;
        }
        let n = libc::getgroups(0, std::ptr::null_mut());
        let mut groups = vec![0 as libc::gid_t; usize::try_from(n).unwrap_or(0)];
        let n = libc::getgroups(n, groups.as_mut_ptr());
        groups.truncate(usize::try_from(n).unwrap_or(0));
        groups.contains(&meta.gid)
    }
}

#[cfg(not(unix))]
fn can_keep(_: &FolderMeta) -> bool {
    true
}

#[cfg(unix)]
fn device(m: &fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::dev(m)
}

#[cfg(not(unix))]
fn device(_: &fs::Metadata) -> u64 {
    0
}

/// The mount points of this process's mount namespace (Linux: `/proc/self/mountinfo`; the
/// fifth field, octal escapes decoded). Empty where it cannot be read.
fn mount_points() -> Vec<PathBuf> {
    let Ok(text) = fs::read_to_string("/proc/self/mountinfo") else {
        return Vec::new();
    };
    text.lines()
        .filter_map(|l| l.split(' ').nth(4))
        .map(|m| PathBuf::from(unescape_mount_path(m)))
        .collect()
}

/// Decodes mountinfo's `\NNN` octal escapes (space, tab, newline, backslash).
fn unescape_mount_path(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let octal = b
            .get(i + 1..i + 4)
            .filter(|d| d.iter().all(|c| (b'0'..=b'7').contains(c)));
        match octal {
            Some(d) if b[i] == b'\\' => {
                let v = d.iter().fold(0u32, |v, c| v * 8 + u32::from(c - b'0'));
                out.push(u8::try_from(v).unwrap_or(b'?'));
                i += 4;
            }
            _ => {
                out.push(b[i]);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Checks the existing `target` (absolute, symbolic links resolved) and its tree before
/// anything changes, and returns the metadata of every folder in it, the target first, by
/// path relative to it, parents before children.
///
/// Refused: a target that is itself a mount point, any entry below it on another file system
/// (`st_dev`) or a mount point below it (a bind mount of the same file system too: the
/// staging copy and the swap must never cross one), and a folder whose owner or group this
/// process cannot give the new generation (another user's folder, for anyone but root).
pub(super) fn survey(
    target: &Path,
    parent: &Path,
) -> Result<Vec<(PathBuf, FolderMeta)>, OutputError> {
    let top = fs::symlink_metadata(target).map_err(io_err("cannot inspect", target))?;
    let up = fs::metadata(parent).map_err(io_err("cannot inspect", parent))?;
    let mounts = mount_points();
    let real = fs::canonicalize(target).unwrap_or_else(|_| target.to_path_buf());
    if device(&top) != device(&up) || mounts.contains(&real) {
        return Err(OutputError::MountPoint(target.to_path_buf()));
    }
    if let Some(m) = mounts.iter().find(|m| m.starts_with(&real)) {
        return Err(OutputError::MountInside {
            out: target.to_path_buf(),
            mount: m.clone(),
        });
    }
    let dev = device(&top);
    let mut folders = vec![(PathBuf::new(), FolderMeta::of(&top))];
    let mut next = 0;
    while next < folders.len() {
        let rel = folders[next].0.clone();
        next += 1;
        let dir = target.join(&rel);
        for e in fs::read_dir(&dir).map_err(io_err("cannot list", &dir))? {
            let e = e.map_err(io_err("cannot list", &dir))?;
            let m = fs::symlink_metadata(e.path()).map_err(io_err("cannot inspect", &e.path()))?;
            // Folders only: on overlayfs a file may report its layer's device, but a mount
            // point of any kind is also in the mount table above.
            if m.is_dir() && device(&m) != dev {
                return Err(OutputError::MountInside {
                    out: target.to_path_buf(),
                    mount: e.path(),
                });
            }
            if m.is_dir() {
                folders.push((rel.join(e.file_name()), FolderMeta::of(&m)));
            }
        }
    }
    if let Some((rel, meta)) = folders.iter().find(|(_, m)| !can_keep(m)) {
        return Err(OutputError::CannotKeepOwner {
            path: target.join(rel),
            uid: meta.uid,
            gid: meta.gid,
        });
    }
    Ok(folders)
}

/// Recreates the tree `from` under the existing folder `to`: folders are created, files
/// hard-linked (copied where linking is not possible), symlinks recreated.
pub(super) fn link_tree(from: &Path, to: &Path) -> Result<(), OutputError> {
    let entries = fs::read_dir(from).map_err(io_err("cannot list", from))?;
    for e in entries {
        let e = e.map_err(io_err("cannot list", from))?;
        let (src, dst) = (e.path(), to.join(e.file_name()));
        let ty = e.file_type().map_err(io_err("cannot inspect", &src))?;
        if ty.is_dir() {
            fs::create_dir(&dst).map_err(io_err("cannot create", &dst))?;
            link_tree(&src, &dst)?;
        } else if ty.is_symlink() {
            let link = fs::read_link(&src).map_err(io_err("cannot read the link", &src))?;
            symlink(&link, &dst).map_err(io_err("cannot create the link", &dst))?;
        } else if fs::hard_link(&src, &dst).is_err() {
            fs::copy(&src, &dst).map_err(io_err("cannot copy", &src))?;
        }
    }
    Ok(())
}

#[cfg(unix)]
fn symlink(link: &Path, dst: &Path) -> io::Result<()> {
    std::os::unix::fs::symlink(link, dst)
}

#[cfg(not(unix))]
fn symlink(link: &Path, dst: &Path) -> io::Result<()> {
    fs::copy(link, dst).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mountinfo_escapes_are_decoded() {
        assert_eq!(unescape_mount_path(r"/tmp/a\040b\134c"), r"/tmp/a b\c");
        assert_eq!(unescape_mount_path(r"/x\04"), r"/x\04");
    }
}

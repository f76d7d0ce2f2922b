//! The room an output needs: the free space of the file system it goes to, held against the
//! bytes the run will write ([`crate::plan::Plan::estimated_bytes`]) before anything is made, so
//! that a full disk stops a run at its start rather than after its last case.

use super::RunError;
use std::path::{Path, PathBuf};

/// The free space to assume instead of the file system's, in bytes: for the tests of a full
/// file system on a machine where none can be mounted.
pub const FREE_BYTES_VARIABLE: &str = "PTOLIFE_TEST_FREE_BYTES";

/// Refuse when the file system that `output` goes to has fewer than `bytes` free; where the
/// free space cannot be found, nothing is refused.
pub(crate) fn check_free_space(output: &Path, bytes: u64) -> Result<(), RunError> {
    if bytes == 0 {
        return Ok(());
    }
    let Some((at, free)) = free_bytes(output) else {
        return Ok(());
    };
    if bytes <= free {
        return Ok(());
    }
    Err(RunError::NoSpace {
        output: output.display().to_string(),
        file_system: at.display().to_string(),
        needed_bytes: bytes,
        free_bytes: free,
    })
}

/// The bytes an unprivileged writer may still put on the file system that the output folder
/// `output` is staged on (its parent's, where the staging folder goes beside it, even if `output`
/// is a mount point or a link), and the existing folder it was asked of.
pub fn free_bytes(output: &Path) -> Option<(PathBuf, u64)> {
    let at = existing_parent(output)?;
    if let Ok(text) = std::env::var(FREE_BYTES_VARIABLE) {
        let free = text.trim().parse().ok()?;
        eprintln!("note: {FREE_BYTES_VARIABLE} says {} are free", shown(free));
        return Some((at, free));
    }
    statvfs_free(&at).map(|free| (at, free))
}

/// The nearest ancestor of `output` that exists (for a relative path, the working folder at
/// the last).
fn existing_parent(output: &Path) -> Option<PathBuf> {
    let absolute = if output.is_absolute() {
        output.to_path_buf()
    } else {
        std::env::current_dir().ok()?.join(output)
    };
    absolute
        .ancestors()
        .skip(1)
        .find(|a| a.is_dir())
        .map(Path::to_path_buf)
}

#[cfg(unix)]
fn statvfs_free(path: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let name = std::ffi::CString::new(path.as_os_str().as_bytes()).ok()?;
    // SAFETY: `statvfs` writes only into the struct it is given, which is plain data that
    // all-zero bytes initialise, and reads only the NUL-terminated name.
    let mut stat: libc::statvfs = unsafe { std::mem::zeroed() };
    if unsafe { libc::statvfs(name.as_ptr(), &mut stat) } != 0 {
        return None;
    }
    // Blocks free to unprivileged users (not f_bfree, which counts root's reserve), in units of
    // the fragment size; both are narrower than u64 on some targets.
    #[allow(clippy::useless_conversion)]
    Some(u64::from(stat.f_bavail).saturating_mul(u64::from(stat.f_frsize)))
}

#[cfg(not(unix))]
fn statvfs_free(_: &Path) -> Option<u64> {
    None
}

/// A byte count as a person reads it: `211.3 MB`, `20.0 MB`, `1.2 GB` (SI units).
pub(crate) fn shown(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b * 1e-9)
    } else if b >= 1e6 {
        format!("{:.1} MB", b * 1e-6)
    } else {
        format!("{:.1} kB", b * 1e-3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_free_space_is_that_of_the_nearest_existing_folder_and_at_most_its_size() {
        let dir = std::env::temp_dir();
        let (at, free) = free_bytes(&dir.join("not/yet/made")).unwrap();
        assert_eq!(at, dir);
        // An output that exists is asked of by its parent, where its staging folder goes.
        assert_eq!(free_bytes(&dir).unwrap().0, dir.parent().unwrap());
        let name = std::ffi::CString::new(dir.to_str().unwrap()).unwrap();
        let mut stat: libc::statvfs = unsafe { std::mem::zeroed() };
        assert_eq!(unsafe { libc::statvfs(name.as_ptr(), &mut stat) }, 0);
        #[allow(clippy::useless_conversion)]
        let size = u64::from(stat.f_blocks) * u64::from(stat.f_frsize);
        assert!(free <= size, "{free} of {size}");
        assert!(check_free_space(&dir.join("x"), 0).is_ok());
        match check_free_space(&dir.join("x"), size + 1) {
            Err(RunError::NoSpace { needed_bytes, .. }) => assert_eq!(needed_bytes, size + 1),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn byte_counts_read_in_si_units() {
        assert_eq!(shown(211_300_000), "211.3 MB");
        assert_eq!(shown(20_971_520), "21.0 MB");
        assert_eq!(shown(1_240_000_000), "1.2 GB");
        assert_eq!(shown(999), "1.0 kB");
    }
}

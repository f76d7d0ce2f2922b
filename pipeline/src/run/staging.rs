//! The staging folder: every output is written beside the output folder and replaces it whole
//! when the run has succeeded, under an advisory lock on the output folder's name; what an
//! earlier run left when it was killed is named (and with `clean` removed), and a swap it left
//! half done is finished or undone.
//!
//! Beside `out/`, a run uses `.out.lock` (held while it runs, holding its pid),
//! `.out.partial-<pid>` (being written), `.out.complete-<pid>` (written, about to be swapped in)
//! and `.out.replaced-<pid>` (the previous output, during the swap). The swap is
//! `partial → complete`, `out → replaced`, `complete → out`, then `replaced` is removed; a run
//! killed between any two of these leaves names from which the next run knows what to do.

use super::{io_error, RunError};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// What a run does about other runs of the same output folder.
#[derive(Debug, Clone, Copy, Default)]
pub struct StagingPolicy {
    /// Remove the staging folders of runs whose process is gone (otherwise they are named).
    pub clean_stale: bool,
    /// Wait for another run that holds the output folder's lock (otherwise refuse, naming it).
    pub wait_for_lock: bool,
}

/// A folder beside the output folder that receives every file of the run; [`Staging::commit`]
/// puts it in the output folder's place, and dropping it uncommitted deletes it, so a failed run
/// leaves neither partial files nor a changed output folder.
pub(crate) struct Staging {
    path: PathBuf,
    output: PathBuf,
    committed: bool,
    /// Held until the staging folder is committed or removed; none for a folder staged inside
    /// this run's own staging folder (a study's variant), which the outer lock covers.
    _lock: Option<File>,
}

/// The staging names of `output`: `(folder, ".<name>")`.
fn names(output: &Path) -> (PathBuf, String) {
    let name = output
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let parent = output
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    (parent, format!(".{name}"))
}

/// Whether process `pid` is running (on Linux, by `/proc`; elsewhere every process is taken to
/// be running, so that nothing of a live run is touched).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// A leftover of an earlier run beside the output folder.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Leftover {
    Partial(u32),
    Complete(u32),
    Replaced(u32),
}

impl Staging {
    /// Take the output folder's lock, deal with what earlier runs left, and make the staging
    /// folder beside `output`; a folder that cannot be made or written is an
    /// [`RunError::Output`], a lock held by another run [`RunError::Busy`] (unless the policy
    /// waits).
    pub(crate) fn new(output: &Path, policy: StagingPolicy) -> Result<Self, RunError> {
        let as_output = |e: RunError| match e {
            RunError::Io { path, source } => RunError::Output { path, source },
            other => other,
        };
        let (parent, stem) = names(output);
        std::fs::create_dir_all(&parent)
            .map_err(io_error(&parent))
            .map_err(as_output)?;
        let own = format!(".partial-{}", std::process::id());
        let nested = parent.ancestors().any(|a| {
            a.file_name()
                .is_some_and(|n| n.to_string_lossy().ends_with(&own))
        });
        let lock = if nested {
            None
        } else {
            let lock = Self::lock(&parent.join(format!("{stem}.lock")), output, policy)
                .map_err(as_output)?;
            Self::recover(&parent, &stem, output, policy)?;
            Some(lock)
        };
        let path = parent.join(format!("{stem}.partial-{}", std::process::id()));
        if path.exists() {
            std::fs::remove_dir_all(&path).map_err(io_error(&path))?;
        }
        std::fs::create_dir_all(&path)
            .map_err(io_error(&path))
            .map_err(as_output)?;
        Ok(Self {
            path,
            output: output.to_path_buf(),
            committed: false,
            _lock: lock,
        })
    }

    /// The advisory lock of `output` (`.<name>.lock`), with this process's pid written in it.
    fn lock(path: &Path, output: &Path, policy: StagingPolicy) -> Result<File, RunError> {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(io_error(path))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = holder.trim().to_string();
                if !policy.wait_for_lock {
                    return Err(RunError::Busy {
                        output: output.display().to_string(),
                        holder,
                    });
                }
                eprintln!(
                    "note: {} is being written by ptolife pid {holder}; waiting for it",
                    output.display()
                );
                file.lock().map_err(io_error(path))?;
            }
            Err(TryLockError::Error(e)) => return Err(io_error(path)(e)),
        }
        file.set_len(0).map_err(io_error(path))?;
        file.rewind().map_err(io_error(path))?;
        writeln!(file, "{}", std::process::id()).map_err(io_error(path))?;
        Ok(file)
    }

    /// Finish or undo a swap an earlier run left half done, and name (or remove) the staging
    /// folders of runs that are gone. Called with the lock held: no run of this output is
    /// writing.
    fn recover(
        parent: &Path,
        stem: &str,
        output: &Path,
        policy: StagingPolicy,
    ) -> Result<(), RunError> {
        let mut leftovers = Vec::new();
        for entry in std::fs::read_dir(parent).map_err(io_error(parent))? {
            let entry = entry.map_err(io_error(parent))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let Some(rest) = name.strip_prefix(stem).and_then(|r| r.strip_prefix('.')) else {
                continue;
            };
            let leftover = [
                ("partial-", Leftover::Partial as fn(u32) -> Leftover),
                ("complete-", Leftover::Complete),
                ("replaced-", Leftover::Replaced),
            ]
            .into_iter()
            .find_map(|(prefix, kind)| {
                let pid: u32 = rest.strip_prefix(prefix)?.parse().ok()?;
                (pid != std::process::id() && !alive(pid)).then(|| kind(pid))
            });
            if let Some(leftover) = leftover {
                leftovers.push((leftover, entry.path()));
            }
        }
        // A completed run first: it is what its user asked for.
        leftovers.sort_by_key(|(l, _)| !matches!(l, Leftover::Complete(_)));
        for (leftover, path) in leftovers {
            match leftover {
                Leftover::Complete(pid) => {
                    let replaced = parent.join(format!("{stem}.replaced-{pid}"));
                    if output.exists() && !replaced.exists() {
                        std::fs::rename(output, &replaced).map_err(io_error(output))?;
                    }
                    std::fs::rename(&path, output).map_err(io_error(output))?;
                    eprintln!(
                        "note: finished the swap of the run (pid {pid}) that stopped between its \
                         renames: {} is its complete output",
                        output.display()
                    );
                }
                Leftover::Replaced(pid) if !output.exists() => {
                    std::fs::rename(&path, output).map_err(io_error(output))?;
                    eprintln!(
                        "note: restored {} from {} (a run, pid {pid}, stopped in its swap)",
                        output.display(),
                        path.display()
                    );
                }
                Leftover::Replaced(_) | Leftover::Partial(_) => {
                    if policy.clean_stale || matches!(leftover, Leftover::Replaced(_)) {
                        std::fs::remove_dir_all(&path).map_err(io_error(&path))?;
                        if matches!(leftover, Leftover::Partial(_)) {
                            eprintln!("note: removed {} (its run is gone)", path.display());
                        }
                    } else {
                        eprintln!(
                            "note: {} is left by a run that is gone ({} MB); `--clean` removes it",
                            path.display(),
                            folder_bytes(&path) / 1_000_000
                        );
                    }
                }
            }
        }
        Ok(())
    }

    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Swap the staging folder in for the output folder, unless a signal has come.
    pub(crate) fn commit(self) -> Result<(), RunError> {
        crate::interrupt::check()?;
        self.commit_despite_signal()
    }

    /// Swap the staging folder in even though a signal has come: for a shard, whose folder
    /// keeps the cases that finished (its manifest names only them).
    pub(crate) fn commit_despite_signal(mut self) -> Result<(), RunError> {
        let (parent, stem) = names(&self.output);
        let pid = std::process::id();
        let complete = parent.join(format!("{stem}.complete-{pid}"));
        std::fs::rename(&self.path, &complete).map_err(io_error(&complete))?;
        self.path = complete;
        let replaced = parent.join(format!("{stem}.replaced-{pid}"));
        if self.output.exists() {
            std::fs::rename(&self.output, &replaced).map_err(io_error(&self.output))?;
        }
        std::fs::rename(&self.path, &self.output).map_err(io_error(&self.output))?;
        self.committed = true;
        if replaced.exists() {
            std::fs::remove_dir_all(&replaced).map_err(io_error(&replaced))?;
        }
        Ok(())
    }
}

/// Bytes of every file under `dir`.
fn folder_bytes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| match e.metadata() {
            Ok(m) if m.is_dir() => folder_bytes(&e.path()),
            Ok(m) => m.len(),
            Err(_) => 0,
        })
        .sum()
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: the run has already failed, and its error is what the user needs.
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder with `out/` holding `old.txt`.
    fn scene(name: &str) -> (PathBuf, PathBuf) {
        let dir =
            std::env::temp_dir().join(format!("ptolife-staging-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let out = dir.join("out");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("old.txt"), "old").unwrap();
        (dir, out)
    }

    /// A pid no process has: above Linux's default pid_max of 4 194 304.
    const GONE: u32 = 4_999_999;

    #[test]
    fn a_commit_replaces_the_output_and_a_drop_leaves_it() {
        let (dir, out) = scene("commit");
        let staging = Staging::new(&out, StagingPolicy::default()).unwrap();
        std::fs::write(staging.path().join("new.txt"), "new").unwrap();
        // A plan staged inside it (a study's variant) leaves no lock file in the output.
        let inner =
            Staging::new(&staging.path().join("variant"), StagingPolicy::default()).unwrap();
        inner.commit().unwrap();
        let inside: Vec<_> = std::fs::read_dir(staging.path()).unwrap().collect();
        assert_eq!(inside.len(), 2, "new.txt and variant/");
        drop(staging);
        assert!(out.join("old.txt").exists());
        let staging = Staging::new(&out, StagingPolicy::default()).unwrap();
        std::fs::write(staging.path().join("new.txt"), "new").unwrap();
        staging.commit().unwrap();
        assert!(out.join("new.txt").exists() && !out.join("old.txt").exists());
        // Only the lock file is left beside it.
        let left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(left.len(), 2, "{left:?}");
        assert!(left.contains(&".out.lock".to_string()));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_second_run_is_refused_with_the_holders_pid() {
        let (dir, out) = scene("busy");
        let first = Staging::new(&out, StagingPolicy::default()).unwrap();
        let second = Staging::new(&out, StagingPolicy::default()).map(|_| ());
        match second {
            Err(RunError::Busy { holder, .. }) => {
                assert_eq!(holder, std::process::id().to_string())
            }
            other => panic!("{other:?}"),
        }
        drop(first);
        assert!(Staging::new(&out, StagingPolicy::default()).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_swap_left_half_done_is_finished_or_undone() {
        // Killed after `out → replaced`, before `complete → out`: the complete run is put in.
        let (dir, out) = scene("finish");
        let complete = dir.join(format!(".out.complete-{GONE}"));
        std::fs::create_dir_all(&complete).unwrap();
        std::fs::write(complete.join("new.txt"), "new").unwrap();
        std::fs::rename(&out, dir.join(format!(".out.replaced-{GONE}"))).unwrap();
        drop(Staging::new(&out, StagingPolicy::default()).unwrap());
        assert!(out.join("new.txt").exists());
        assert!(!dir.join(format!(".out.replaced-{GONE}")).exists());
        // Killed after `out → replaced` of a run that never completed: the old output is back.
        let (dir, out) = scene("undo");
        std::fs::rename(&out, dir.join(format!(".out.replaced-{GONE}"))).unwrap();
        drop(Staging::new(&out, StagingPolicy::default()).unwrap());
        assert!(out.join("old.txt").exists());
        // A stale staging folder is named, and removed with `clean_stale`.
        let stale = dir.join(format!(".out.partial-{GONE}"));
        std::fs::create_dir_all(&stale).unwrap();
        drop(Staging::new(&out, StagingPolicy::default()).unwrap());
        assert!(stale.exists());
        let clean = StagingPolicy {
            clean_stale: true,
            ..StagingPolicy::default()
        };
        drop(Staging::new(&out, clean).unwrap());
        assert!(!stale.exists());
        assert!(out.join("old.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
        std::fs::remove_dir_all(
            dir.with_file_name(format!("ptolife-staging-finish-{}", std::process::id())),
        )
        .unwrap();
    }
}

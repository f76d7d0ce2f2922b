//! The staging folder: every output is written beside the output folder and replaces it whole
//! when the run has succeeded, under an advisory lock on the output folder's name; what an
//! earlier run left when it was killed is named (and with `clean` removed), and a swap it left
//! half done is finished or undone. Before anything is made, the output folder is checked to
//! be ptolife's to replace ([`super::ownership`]) and its file system to have room for what the
//! run will write ([`super::free_space`]).
//!
//! Beside `out/`, a run uses `.out.lock` (held while it runs, holding its pid, removed when the
//! run ends), `.out.partial-<pid>` (being written), `.out.complete-<pid>` (written, about to be
//! swapped in) and `.out.replaced-<pid>` (the previous output, during the swap). The swap is
//! `partial → complete`, `out → replaced`, `complete → out`, then `replaced` is removed; a run
//! killed between any two of these leaves names from which the next run knows what to do.

use super::free_space::check_free_space;
use super::ownership::{check_contents, check_folder, OutputKind, OutputMarker};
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
    /// Replace an output folder that ptolife did not write, or that holds entries it did not
    /// write, and a file that is not a recording where the recording is saved (otherwise
    /// refuse, naming it).
    pub force: bool,
}

/// A folder beside the output folder that receives every file of the run; [`Staging::commit`]
/// puts it in the output folder's place, and dropping it uncommitted deletes it, so a failed run
/// leaves neither partial files nor a changed output folder.
pub(crate) struct Staging {
    path: PathBuf,
    output: PathBuf,
    /// What the folder is marked as when committed.
    kind: OutputKind,
    /// Replace the output folder even if it is not ptolife's.
    force: bool,
    /// The folder is in the output's place, or kept beside it: not removed when dropped.
    settled: bool,
    /// Held until the staging folder is committed or removed; none for a folder staged inside
    /// this run's own staging folder (a study's variant), which the outer lock covers.
    lock: Option<OutputLock>,
}

/// The advisory lock of an output folder: `.<name>.lock` beside it, locked and holding this
/// process's pid; removed (while still locked) when dropped, so that a run leaves nothing
/// beside its output.
struct OutputLock {
    /// Open (and so locked) until the lock is dropped.
    file: File,
    path: PathBuf,
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // Removed before the file closes and the lock goes: a run waiting on this file finds
        // it gone once it has the lock and takes a new one ([`Staging::lock`]). Best effort: a
        // lock file left is only a name.
        if cfg!(unix) && same_file(&self.file, &self.path) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Whether `path` still names the open `file` (on Unix, by device and inode; elsewhere lock
/// files are never removed, so it always does).
fn same_file(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), std::fs::metadata(path)) {
            (Ok(open), Ok(named)) => open.dev() == named.dev() && open.ino() == named.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

/// The staging names of `output`: `(folder, ".<name>")`.
fn names(output: &Path) -> (PathBuf, String) {
    let name = output
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .expect("an output folder has a name of its own (checked by `check_folder`)");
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
    /// Check that `output` is ptolife's to replace and that its file system has room for the
    /// `bytes` the run will write (asked only of a folder not staged inside this run's own: a
    /// study's variants are in the study's estimate), then take the output folder's lock, deal with what earlier
    /// runs left, and make the staging folder beside `output`, to be marked as `kind` when
    /// committed. A folder that is not ptolife's is [`RunError::Foreign`] (unless the policy
    /// forces), too little room [`RunError::NoSpace`], both found before anything is made; a
    /// folder that cannot be made or written is an [`RunError::Output`], a lock held by another
    /// run [`RunError::Busy`] (unless the policy waits).
    pub(crate) fn new(
        output: &Path,
        kind: OutputKind,
        bytes: impl FnOnce() -> u64,
        policy: StagingPolicy,
    ) -> Result<Self, RunError> {
        let as_output = |e: RunError| match e {
            RunError::Io { path, source } => RunError::Output { path, source },
            other => other,
        };
        let own = format!(".partial-{}", std::process::id());
        let nested = output.ancestors().skip(1).any(|a| {
            a.file_name()
                .is_some_and(|n| n.to_string_lossy().ends_with(&own))
        });
        if !nested {
            check_folder(output, kind, policy.force)?;
            check_free_space(output, bytes())?;
        }
        let (parent, stem) = names(output);
        std::fs::create_dir_all(&parent)
            .map_err(io_error(&parent))
            .map_err(as_output)?;
        let lock = if nested {
            None
        } else {
            let lock = Self::lock(&parent.join(format!("{stem}.lock")), output, policy)
                .map_err(as_output)?;
            // Again with the lock held: while this run waited for it, a file may have come.
            check_folder(output, kind, policy.force)?;
            Self::recover(&parent, &stem, output, kind, policy)?;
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
            kind,
            force: policy.force,
            settled: false,
            lock,
        })
    }

    /// The advisory lock of `output` (`.<name>.lock`), with this process's pid written in it.
    fn lock(path: &Path, output: &Path, policy: StagingPolicy) -> Result<OutputLock, RunError> {
        let mut noted = false;
        loop {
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
                    if !noted {
                        eprintln!(
                            "note: {} is being written by ptolife pid {holder}; waiting for it",
                            output.display()
                        );
                        noted = true;
                    }
                    file.lock().map_err(io_error(path))?;
                }
                Err(TryLockError::Error(e)) => return Err(io_error(path)(e)),
            }
            // The run that held the lock removes its file before it lets go: a lock on a file
            // that is no longer the one named `path` locks nothing, so take the new one.
            if !same_file(&file, path) {
                continue;
            }
            file.set_len(0).map_err(io_error(path))?;
            file.rewind().map_err(io_error(path))?;
            writeln!(file, "{}", std::process::id()).map_err(io_error(path))?;
            return Ok(OutputLock {
                file,
                path: path.to_path_buf(),
            });
        }
    }

    /// Finish or undo a swap an earlier run left half done, and name (or remove) the staging
    /// folders of runs that are gone. Called with the lock held: no run of this output is
    /// writing.
    fn recover(
        parent: &Path,
        stem: &str,
        output: &Path,
        kind: OutputKind,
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
                    // The output, checked to be ptolife's before this was called, goes.
                    let replaced = parent.join(format!("{stem}.replaced-{pid}"));
                    let moved = output.exists() && !replaced.exists();
                    if moved {
                        std::fs::rename(output, &replaced).map_err(io_error(output))?;
                    }
                    std::fs::rename(&path, output).map_err(io_error(output))?;
                    if moved {
                        std::fs::remove_dir_all(&replaced).map_err(io_error(&replaced))?;
                    }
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
                // An old output that a swap had moved away, which a user's file may have
                // reached before it was (a run stopped between its rename and its check): it
                // goes only when it holds nothing but ptolife's.
                Leftover::Replaced(_)
                    if check_contents(
                        &path,
                        &path,
                        OutputMarker::read(&path).map_or(kind, |m| m.kind),
                        policy.force,
                    )
                    .is_err() =>
                {
                    eprintln!(
                        "note: {} is an earlier output of {} that holds what ptolife did not \
                         write: left as it is",
                        path.display(),
                        output.display()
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
        OutputMarker::write(&self.path, self.kind)?;
        let (parent, stem) = names(&self.output);
        let pid = std::process::id();
        let complete = parent.join(format!("{stem}.complete-{pid}"));
        std::fs::rename(&self.path, &complete).map_err(io_error(&complete))?;
        self.path = complete;
        let replaced = parent.join(format!("{stem}.replaced-{pid}"));
        if self.output.exists() {
            std::fs::rename(&self.output, &replaced).map_err(io_error(&self.output))?;
            // Checked again once no path leads into it: what the user put into the old output
            // while the run went is theirs. The old output goes back, the new one stays beside
            // it, and the next run puts it in place once the user's files are moved out.
            if self.lock.is_some() {
                if let Err(e) = check_contents(&replaced, &self.output, self.kind, self.force) {
                    std::fs::rename(&replaced, &self.output).map_err(io_error(&self.output))?;
                    self.settled = true;
                    return Err(RunError::Unplaced {
                        reason: Box::new(e),
                        kept: self.path.display().to_string(),
                    });
                }
            }
        }
        std::fs::rename(&self.path, &self.output).map_err(io_error(&self.output))?;
        self.settled = true;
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
        if !self.settled {
            // Best effort: the run has already failed, and its error is what the user needs.
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::ownership::{Foreign, MARKER};

    /// A fresh folder with `out/`, a ptolife output, holding `old.txt`.
    fn scene(name: &str) -> (PathBuf, PathBuf) {
        let dir =
            std::env::temp_dir().join(format!("ptolife-staging-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let out = dir.join("out");
        std::fs::create_dir_all(&out).unwrap();
        fill(&out, "old");
        OutputMarker::write(&out, OutputKind::Run).unwrap();
        (dir, out)
    }

    /// `resolved.yaml` and `<name>.txt` in `dir`, as a run's files.
    fn fill(dir: &Path, name: &str) {
        std::fs::write(dir.join("resolved.yaml"), format!("name: {name}\n")).unwrap();
        std::fs::write(dir.join(format!("{name}.txt")), name).unwrap();
    }

    fn stage(out: &Path, policy: StagingPolicy) -> Result<Staging, RunError> {
        Staging::new(out, OutputKind::Run, || 0, policy)
    }

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// A pid no process has: above Linux's default pid_max of 4 194 304.
    const GONE: u32 = 4_999_999;

    #[test]
    fn a_commit_replaces_the_output_and_a_drop_leaves_it() {
        let (dir, out) = scene("commit");
        let staging = stage(&out, StagingPolicy::default()).unwrap();
        fill(staging.path(), "new");
        // A plan staged inside it (a study's variant) leaves no lock file in the output.
        let inner = stage(&staging.path().join("variant"), StagingPolicy::default()).unwrap();
        fill(inner.path(), "variant");
        inner.commit().unwrap();
        assert_eq!(
            names_in(staging.path()),
            ["new.txt", "resolved.yaml", "variant"]
        );
        assert_eq!(
            names_in(&staging.path().join("variant")),
            [MARKER, "resolved.yaml", "variant.txt"]
        );
        drop(staging);
        assert!(out.join("old.txt").exists());
        let staging = stage(&out, StagingPolicy::default()).unwrap();
        fill(staging.path(), "new");
        staging.commit().unwrap();
        assert_eq!(names_in(&out), [MARKER, "new.txt", "resolved.yaml"]);
        let marker = OutputMarker::read(&out).unwrap();
        assert_eq!(marker.entries, ["new.txt", "resolved.yaml"]);
        // Nothing is left beside it: the lock file went with the run.
        assert_eq!(names_in(&dir), ["out"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_folder_that_is_not_ptolifes_is_refused_before_anything_is_made() {
        let dir = std::env::temp_dir().join(format!("ptolife-staging-mine-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mine = dir.join("mine");
        std::fs::create_dir_all(&mine).unwrap();
        std::fs::write(mine.join("thesis.tex"), "mine").unwrap();
        match stage(&mine, StagingPolicy::default()) {
            Err(RunError::Foreign(Foreign::Unmarked { entries: 1, .. })) => {}
            other => panic!("{:?}", other.map(|_| ())),
        }
        assert_eq!(names_in(&dir), ["mine"], "no lock, no staging folder");
        // With force it is replaced.
        let force = StagingPolicy {
            force: true,
            ..StagingPolicy::default()
        };
        let staging = stage(&mine, force).unwrap();
        fill(staging.path(), "new");
        staging.commit().unwrap();
        assert_eq!(names_in(&mine), [MARKER, "new.txt", "resolved.yaml"]);
        // A file put into the output while a run goes is the user's: the commit leaves the old
        // output as it is, and keeps the new one beside it.
        let staging = stage(&mine, StagingPolicy::default()).unwrap();
        fill(staging.path(), "newer");
        std::fs::write(mine.join("notes.txt"), "mine").unwrap();
        let kept = format!(".mine.complete-{}", std::process::id());
        match staging.commit() {
            Err(RunError::Unplaced { reason, kept: at }) => {
                assert!(matches!(*reason, RunError::Foreign(Foreign::Added { .. })));
                assert_eq!(at, dir.join(&kept).display().to_string());
            }
            other => panic!("{other:?}"),
        }
        assert!(mine.join("notes.txt").exists() && mine.join("new.txt").exists());
        assert_eq!(names_in(&dir), [kept.as_str(), "mine"]);
        assert!(dir.join(&kept).join("newer.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_second_run_is_refused_with_the_holders_pid() {
        let (dir, out) = scene("busy");
        let first = stage(&out, StagingPolicy::default()).unwrap();
        let second = stage(&out, StagingPolicy::default()).map(|_| ());
        match second {
            Err(RunError::Busy { holder, .. }) => {
                assert_eq!(holder, std::process::id().to_string())
            }
            other => panic!("{other:?}"),
        }
        // A run that waits gets the lock when the first is done, whichever comes first.
        let waiting = std::thread::spawn({
            let out = out.clone();
            move || {
                let wait = StagingPolicy {
                    wait_for_lock: true,
                    ..StagingPolicy::default()
                };
                drop(stage(&out, wait).unwrap());
            }
        });
        drop(first);
        waiting.join().unwrap();
        assert!(stage(&out, StagingPolicy::default()).is_ok());
        assert_eq!(names_in(&dir), ["out"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_lock_on_a_file_since_removed_is_known_as_such() {
        let (dir, _) = scene("stale-lock");
        let path = dir.join(".out.lock");
        std::fs::write(&path, "1").unwrap();
        let file = File::open(&path).unwrap();
        assert!(same_file(&file, &path));
        std::fs::remove_file(&path).unwrap();
        assert!(!same_file(&file, &path));
        std::fs::write(&path, "2").unwrap();
        assert_eq!(same_file(&file, &path), cfg!(not(unix)));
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
        drop(stage(&out, StagingPolicy::default()).unwrap());
        assert!(out.join("new.txt").exists());
        assert!(!dir.join(format!(".out.replaced-{GONE}")).exists());
        // Killed after `partial → complete`, before `out → replaced`: the same, and the old
        // output goes.
        let (dir, out) = scene("finish-early");
        let complete = dir.join(format!(".out.complete-{GONE}"));
        std::fs::create_dir_all(&complete).unwrap();
        std::fs::write(complete.join("new.txt"), "new").unwrap();
        drop(stage(&out, StagingPolicy::default()).unwrap());
        assert!(out.join("new.txt").exists() && !out.join("old.txt").exists());
        assert_eq!(names_in(&dir), ["out"]);
        std::fs::remove_dir_all(&dir).unwrap();
        // An old output moved away that holds a file of the user's stays.
        let (dir, out) = scene("replaced-foreign");
        let replaced = dir.join(format!(".out.replaced-{GONE}"));
        std::fs::create_dir_all(&replaced).unwrap();
        std::fs::write(replaced.join("notes.txt"), "mine").unwrap();
        drop(stage(&out, StagingPolicy::default()).unwrap());
        assert!(replaced.join("notes.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
        // Killed after `out → replaced` of a run that never completed: the old output is back.
        let (dir, out) = scene("undo");
        std::fs::rename(&out, dir.join(format!(".out.replaced-{GONE}"))).unwrap();
        drop(stage(&out, StagingPolicy::default()).unwrap());
        assert!(out.join("old.txt").exists());
        // A stale staging folder is named, and removed with `clean_stale`.
        let stale = dir.join(format!(".out.partial-{GONE}"));
        std::fs::create_dir_all(&stale).unwrap();
        drop(stage(&out, StagingPolicy::default()).unwrap());
        assert!(stale.exists());
        let clean = StagingPolicy {
            clean_stale: true,
            ..StagingPolicy::default()
        };
        drop(stage(&out, clean).unwrap());
        assert!(!stale.exists());
        assert!(out.join("old.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
        std::fs::remove_dir_all(
            dir.with_file_name(format!("ptolife-staging-finish-{}", std::process::id())),
        )
        .unwrap();
    }
}

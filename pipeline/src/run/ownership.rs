//! Which folders and files a run may replace. Every folder ptolife writes carries a marker,
//! `.ptolife-output`, naming the version, the kind of output, the hash of the plan it ran and
//! every entry it wrote; an existing folder is replaced only when it is empty or holds nothing
//! its marker does not list, unless the user forces it. A recording saved outside the output
//! folder replaces only a Rerun recording.
//!
//! Main types: [`OutputKind`], [`OutputMarker`], [`Foreign`] (why a folder or file is refused).

use super::{io_error, RunError};
use rerun::external::re_log_encoding::rrd::{OLD_RRD_FOURCC, RRD_FOURCC};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::Path;

/// The marker's file name, in every output folder.
pub const MARKER: &str = ".ptolife-output";

/// At most this many foreign entries are named in a message; the count says how many there are.
const NAMED: usize = 5;

/// What kind of output a folder is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutputKind {
    /// One plan's run (or a merge of its shards), a study's variant or point.
    Run,
    /// A study's folder (or a merge of its shards).
    Study,
    /// One shard of a run.
    Shard,
    /// `ptolife calibrate`'s folder.
    Calibration,
}

impl OutputKind {
    /// The kind as the marker writes it.
    fn name(self) -> &'static str {
        match self {
            OutputKind::Run => "run",
            OutputKind::Study => "study",
            OutputKind::Shard => "shard",
            OutputKind::Calibration => "calibration",
        }
    }

    /// The file in the folder that holds the plan it ran, whose sha256 the marker states.
    fn plan_file(self) -> &'static str {
        match self {
            OutputKind::Calibration => "calibrated.yaml",
            _ => "resolved.yaml",
        }
    }
}

/// The contents of `.ptolife-output`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputMarker {
    /// What the file is, for a user who opens it.
    pub about: String,
    /// The version of ptolife that wrote the folder.
    pub version: String,
    /// What kind of output it is.
    pub kind: OutputKind,
    /// The file holding the plan (`resolved.yaml`, `calibrated.yaml`).
    pub plan_file: String,
    /// That file's sha256 (for `resolved.yaml`, the plan's hash that `ptolife plan` prints).
    pub plan_sha256: String,
    /// Every file and folder ptolife wrote in it, by its path from the folder (`/`-separated),
    /// sorted; the marker itself is not listed.
    pub entries: Vec<String>,
}

const ABOUT: &str = "ptolife wrote this folder. A later run may replace it whole, and refuses \
                     to while it holds anything not listed in `entries`.";

impl OutputMarker {
    /// Write the marker of the folder `dir` holds now, of `kind`.
    pub(crate) fn write(dir: &Path, kind: OutputKind) -> Result<(), RunError> {
        let plan = dir.join(kind.plan_file());
        let plan_sha256 = match std::fs::read(&plan) {
            Ok(bytes) => crate::shard::sha256_hex(&bytes),
            Err(e) => return Err(io_error(&plan)(e)),
        };
        let marker = OutputMarker {
            about: ABOUT.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            kind,
            plan_file: kind.plan_file().into(),
            plan_sha256,
            entries: entries(dir).map_err(io_error(dir))?,
        };
        let path = dir.join(MARKER);
        let text = serde_json::to_string_pretty(&marker).expect("the marker serialises") + "\n";
        std::fs::write(&path, text).map_err(io_error(&path))
    }

    /// The marker of `dir`, if it has one that reads.
    pub fn read(dir: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(dir.join(MARKER)).ok()?;
        serde_json::from_str(&text).ok()
    }
}

/// Every entry under `dir` but the marker, by its `/`-separated path, sorted; symbolic links
/// are entries, not followed.
fn entries(dir: &Path) -> std::io::Result<Vec<String>> {
    fn walk(dir: &Path, prefix: &str, out: &mut Vec<String>) -> std::io::Result<()> {
        for entry in std::fs::read_dir(dir)? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if prefix.is_empty() && name == MARKER {
                continue;
            }
            let path = format!("{prefix}{name}");
            if entry.file_type()?.is_dir() {
                walk(&entry.path(), &format!("{path}/"), out)?;
            }
            out.push(path);
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, "", &mut out)?;
    out.sort();
    Ok(out)
}

/// Why a run refuses to replace a folder or a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Foreign {
    /// A folder without a marker: `entries` at its top level.
    Unmarked {
        /// The folder.
        folder: String,
        /// How many entries it holds.
        entries: usize,
        /// Its `resolved.yaml` says ptolife wrote it, in a version before outputs were marked.
        earlier_ptolife: bool,
    },
    /// A ptolife output that holds entries its marker does not list.
    Added {
        /// The folder.
        folder: String,
        /// How many entries it holds, at every depth.
        entries: usize,
        /// The entries its marker does not list (the topmost of each added tree).
        added: Vec<String>,
    },
    /// A ptolife output of another kind (a shard folder where a run's output would go).
    OtherKind {
        /// The folder.
        folder: String,
        /// What it is.
        theirs: OutputKind,
        /// What the run writes.
        ours: OutputKind,
    },
    /// A symbolic link where the output folder should be: the run would replace the link, not
    /// write where it points.
    Link {
        /// The path.
        path: String,
    },
    /// A file where the output folder should be.
    NotAFolder {
        /// The path.
        path: String,
    },
    /// A file that is not a Rerun recording where the recording is to be saved.
    NotARecording {
        /// The file.
        file: String,
    },
}

impl std::fmt::Display for Foreign {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let plural = |n: usize| if n == 1 { "entry" } else { "entries" };
        match self {
            Foreign::Unmarked {
                folder,
                entries,
                earlier_ptolife,
            } => {
                write!(
                    f,
                    "{folder} holds {entries} {} and no {MARKER}: ptolife did not write it, so \
                     it refuses to replace it (that would delete them). Give a new or empty \
                     folder with --out, or --force to replace it anyway",
                    plural(*entries)
                )?;
                if *earlier_ptolife {
                    write!(
                        f,
                        " (its resolved.yaml is an earlier ptolife's, from before outputs were \
                         marked: if nothing else in it is yours, --force once)"
                    )?;
                }
                Ok(())
            }
            Foreign::Added {
                folder,
                entries,
                added,
            } => {
                let mut named: Vec<&str> = added.iter().take(NAMED).map(String::as_str).collect();
                if added.len() > NAMED {
                    named.push("…");
                }
                write!(
                    f,
                    "{folder} is a ptolife output, but {} of the {entries} {} in it {} not \
                     ptolife's ({}): it refuses to replace it (that would delete them). Move \
                     them out, or give --force to replace it anyway",
                    added.len(),
                    plural(*entries),
                    if added.len() == 1 { "is" } else { "are" },
                    named.join(", ")
                )
            }
            Foreign::OtherKind {
                folder,
                theirs,
                ours,
            } => write!(
                f,
                "{folder} is a ptolife {} folder; this writes a {} folder: give another --out, \
                 or --force to replace it anyway",
                theirs.name(),
                ours.name()
            ),
            Foreign::Link { path } => write!(
                f,
                "{path} is a symbolic link: give the folder it points to as --out, or --force to \
                 replace the link (not what it points to) by the output"
            ),
            Foreign::NotAFolder { path } => write!(
                f,
                "{path} is a file, not a folder: the output folder cannot take its place; give \
                 another --out"
            ),
            Foreign::NotARecording { file } => write!(
                f,
                "rerun.save: {file} exists and is not a Rerun recording: a run refuses to \
                 replace it; give another file, or --force to replace it anyway"
            ),
        }
    }
}

/// Whether `folder` may be replaced by an output of `kind`: it is missing, empty or a ptolife
/// output of the same kind holding nothing its marker does not list; with `force`, any folder
/// (or a symbolic link, which is replaced, not followed). A file never.
pub(crate) fn check_folder(folder: &Path, kind: OutputKind, force: bool) -> Result<(), RunError> {
    let shown = || folder.display().to_string();
    if folder.file_name().is_none() {
        // `.`, `..` or `/`: a folder that cannot be renamed away to put the output in its place.
        return Err(RunError::Output {
            path: shown(),
            source: std::io::Error::other("expected a folder of its own, such as out/run1"),
        });
    }
    let metadata = match std::fs::symlink_metadata(folder) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(RunError::Output {
                path: shown(),
                source: e,
            })
        }
    };
    if metadata.is_symlink() {
        return if force {
            Ok(())
        } else {
            Err(RunError::Foreign(Foreign::Link { path: shown() }))
        };
    }
    if !metadata.is_dir() {
        return Err(RunError::Foreign(Foreign::NotAFolder { path: shown() }));
    }
    check_contents(folder, folder, kind, force)
}

/// [`check_folder`] of what the folder `held` holds, reported as `folder`: the commit renames
/// the output away before it looks, so that nothing can be put into it unseen.
pub(crate) fn check_contents(
    held: &Path,
    folder: &Path,
    kind: OutputKind,
    force: bool,
) -> Result<(), RunError> {
    if force {
        return Ok(());
    }
    let shown = || folder.display().to_string();
    let as_output = |source| RunError::Output {
        path: shown(),
        source,
    };
    let foreign = match OutputMarker::read(held) {
        Some(marker) if marker.kind != kind => Some(Foreign::OtherKind {
            folder: shown(),
            theirs: marker.kind,
            ours: kind,
        }),
        Some(marker) => {
            let listed: BTreeSet<&str> = marker.entries.iter().map(String::as_str).collect();
            let found = entries(held).map_err(as_output)?;
            let count = found.len();
            // An added folder is named once, not with everything in it: sorted, a folder
            // comes before what it holds.
            let mut added: Vec<String> = Vec::new();
            for entry in found {
                let inside_added = added.iter().any(|a| {
                    entry
                        .strip_prefix(a.as_str())
                        .is_some_and(|r| r.starts_with('/'))
                });
                if !listed.contains(entry.as_str()) && !inside_added {
                    added.push(entry);
                }
            }
            (!added.is_empty()).then(|| Foreign::Added {
                folder: shown(),
                entries: count,
                added,
            })
        }
        None => {
            let count = std::fs::read_dir(held).map_err(as_output)?.count();
            let earlier_ptolife = std::fs::read_to_string(held.join("resolved.yaml"))
                .is_ok_and(|text| text.starts_with("# Resolved by ptolife"));
            (count > 0).then(|| Foreign::Unmarked {
                folder: shown(),
                entries: count,
                earlier_ptolife,
            })
        }
    };
    foreign.map_or(Ok(()), |f| Err(RunError::Foreign(f)))
}

/// Whether the recording may be saved to `file` outside the output folder: it is missing or a
/// Rerun recording (which a run saves again); with `force`, any file.
pub(crate) fn check_recording_file(file: &Path, force: bool) -> Result<(), RunError> {
    if force || !file.exists() {
        return Ok(());
    }
    let mut fourcc = [0u8; 4];
    let is_recording = std::fs::File::open(file)
        .and_then(|mut f| f.read_exact(&mut fourcc))
        .is_ok()
        && (fourcc == RRD_FOURCC || OLD_RRD_FOURCC.contains(&fourcc));
    if is_recording {
        Ok(())
    } else {
        Err(RunError::Foreign(Foreign::NotARecording {
            file: file.display().to_string(),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ptolife-owner-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("out/cycles")).unwrap();
        std::fs::write(dir.join("out/resolved.yaml"), "name: x\n").unwrap();
        std::fs::write(dir.join("out/cycles/a.parquet"), "a").unwrap();
        dir
    }

    fn refusal(folder: &Path, force: bool) -> Option<Foreign> {
        match check_folder(folder, OutputKind::Run, force) {
            Ok(()) => None,
            Err(RunError::Foreign(f)) => Some(f),
            Err(other) => panic!("{other}"),
        }
    }

    #[test]
    fn a_marked_folder_lists_what_it_holds_and_is_replaceable() {
        let dir = scene("marked");
        let out = dir.join("out");
        assert!(matches!(
            refusal(&out, false),
            Some(Foreign::Unmarked {
                entries: 2,
                earlier_ptolife: false,
                ..
            })
        ));
        std::fs::write(
            out.join("resolved.yaml"),
            "# Resolved by ptolife 0.1.0: …\n",
        )
        .unwrap();
        assert!(matches!(
            refusal(&out, false),
            Some(Foreign::Unmarked {
                earlier_ptolife: true,
                ..
            })
        ));
        std::fs::write(out.join("resolved.yaml"), "name: x\n").unwrap();
        assert_eq!(refusal(&out, true), None);
        OutputMarker::write(&out, OutputKind::Run).unwrap();
        let marker = OutputMarker::read(&out).unwrap();
        assert_eq!(
            marker.entries,
            ["cycles", "cycles/a.parquet", "resolved.yaml"]
        );
        assert_eq!(marker.version, env!("CARGO_PKG_VERSION"));
        // `printf 'name: x\n' | sha256sum`.
        assert_eq!(
            marker.plan_sha256,
            "a2a79ea37edb1963efaae29281523ab441a8a99df048d204f22f3f413e325afc"
        );
        assert_eq!(refusal(&out, false), None);
        // An output of another kind is not replaced by this one.
        assert!(matches!(
            check_folder(&out, OutputKind::Shard, false),
            Err(RunError::Foreign(Foreign::OtherKind {
                theirs: OutputKind::Run,
                ours: OutputKind::Shard,
                ..
            }))
        ));
        // A file of the user's anywhere in it makes it foreign again; a folder of them is named
        // once.
        std::fs::create_dir_all(out.join("cycles/mine/deeper")).unwrap();
        std::fs::write(out.join("cycles/mine/deeper/n.txt"), "mine").unwrap();
        std::fs::write(out.join("notes.txt"), "mine").unwrap();
        // A folder that sorts between a listed folder and what it holds is named apart.
        std::fs::create_dir_all(out.join("cycles-x")).unwrap();
        match refusal(&out, false) {
            Some(Foreign::Added { entries, added, .. }) => {
                assert_eq!(entries, 8);
                assert_eq!(added, ["cycles-x", "cycles/mine", "notes.txt"]);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(refusal(&out, true), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_or_empty_folder_is_fine_and_a_file_never() {
        let dir = scene("empty");
        assert_eq!(refusal(&dir.join("new"), false), None);
        std::fs::create_dir_all(dir.join("empty")).unwrap();
        assert_eq!(refusal(&dir.join("empty"), false), None);
        std::fs::write(dir.join("file"), "x").unwrap();
        assert!(matches!(
            refusal(&dir.join("file"), true),
            Some(Foreign::NotAFolder { .. })
        ));
        for unnamed in [".", "..", "/", "out/.."] {
            assert!(matches!(
                check_folder(Path::new(unnamed), OutputKind::Run, true),
                Err(RunError::Output { .. })
            ));
        }
        // A link is refused, not followed; with force the link (not its folder) is replaced.
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("empty"), dir.join("link")).unwrap();
            assert!(matches!(
                refusal(&dir.join("link"), false),
                Some(Foreign::Link { .. })
            ));
            assert_eq!(refusal(&dir.join("link"), true), None);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_recording_replaces_only_a_recording() {
        let dir = scene("recording");
        let rrd = dir.join("old.rrd");
        assert!(check_recording_file(&rrd, false).is_ok());
        std::fs::write(&rrd, b"RRF2 and the rest").unwrap();
        assert!(check_recording_file(&rrd, false).is_ok());
        let thesis = dir.join("thesis.pdf");
        std::fs::write(&thesis, b"%PDF-1.7").unwrap();
        assert!(matches!(
            check_recording_file(&thesis, false),
            Err(RunError::Foreign(Foreign::NotARecording { .. }))
        ));
        assert!(check_recording_file(&thesis, true).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! A shard folder's `manifest.json`: the plan's hash, the version that wrote it, which shard it
//! is, and every file it vouches for (the plan's `resolved.yaml`, then each case's files) with
//! its size and sha256.

use super::ShardIndex;
use ptolife_reports::StageTimings;
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::Path;

/// The manifest's name in a shard folder.
pub const MANIFEST: &str = "manifest.json";

/// What `format` says: a change of the layout changes it.
pub const FORMAT: &str = "ptolife-shard/1";

/// What is wrong with a shard folder's manifest, or with a file it vouches for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardFileError {
    /// A file the manifest names cannot be read.
    #[error("{path}: cannot be read: {message}")]
    Unreadable {
        /// The file, relative to the shard folder.
        path: String,
        /// Why.
        message: String,
    },
    /// It has another size than the manifest's.
    #[error("{path}: {bytes} bytes, the manifest says {expected} (truncated or rewritten)")]
    Size {
        /// The file, relative to the shard folder.
        path: String,
        /// Its size.
        bytes: u64,
        /// The manifest's.
        expected: u64,
    },
    /// Its content is not what the manifest's sha256 says.
    #[error("{path}: its sha256 is not the manifest's (the file is corrupt)")]
    Digest {
        /// The file, relative to the shard folder.
        path: String,
    },
    /// The folder has no readable manifest.
    #[error("{path}: {message} (not a shard folder, or its task did not finish)")]
    Missing {
        /// The manifest's path.
        path: String,
        /// Why it cannot be read.
        message: String,
    },
    /// The manifest is not one.
    #[error("{path}: not a shard manifest: {message}")]
    Malformed {
        /// The manifest's path.
        path: String,
        /// What the JSON reader said.
        message: String,
    },
    /// A manifest of another layout.
    #[error("{path}: format {found:?}, this ptolife reads {FORMAT:?}")]
    Format {
        /// The manifest's path.
        path: String,
        /// Its `format`.
        found: String,
    },
}

/// A shard folder's manifest.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// The ptolife version that wrote the shard: shards of different versions are not merged.
    pub ptolife_version: String,
    /// sha256 of the pipeline's complete `resolved.yaml` ([`super::plan_hash`]).
    pub plan_hash: String,
    /// Which shard of how many.
    pub shard: ShardIndex,
    /// The shard's own files: `resolved.yaml`.
    pub files: Vec<FileEntry>,
    /// Every case the shard ran, in the plan's order.
    pub cases: Vec<CaseEntry>,
}

/// One case of a shard and its files.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseEntry {
    /// The case's id ([`super::Case::id`]).
    pub id: String,
    /// The wall time of each of its stages where it ran.
    pub timings: StageTimings,
    /// Its record (`cases/<id>.cbor`) first, then its per-mode files.
    pub files: Vec<FileEntry>,
}

/// A file a manifest vouches for.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FileEntry {
    /// Relative to the shard folder, with `/` between components.
    pub path: String,
    /// Its size \[bytes\].
    pub bytes: u64,
    /// sha256 of its content, in hex.
    pub sha256: String,
}

impl FileEntry {
    /// The entry of the file `relative` (with `/` between components) in `root`, read once.
    pub fn of(root: &Path, relative: &str) -> std::io::Result<Self> {
        let (bytes, sha256) = digest(&root.join(relative))?;
        Ok(Self {
            path: relative.to_string(),
            bytes,
            sha256,
        })
    }

    /// Whether the file in `root` is the one vouched for; if not, what is wrong with it.
    pub fn check(&self, root: &Path) -> Result<(), ShardFileError> {
        let path = self.path.clone();
        let (bytes, sha256) =
            digest(&root.join(&self.path)).map_err(|e| ShardFileError::Unreadable {
                path: path.clone(),
                message: e.to_string(),
            })?;
        if bytes != self.bytes {
            return Err(ShardFileError::Size {
                path,
                bytes,
                expected: self.bytes,
            });
        }
        if sha256 != self.sha256 {
            return Err(ShardFileError::Digest { path });
        }
        Ok(())
    }
}

/// Size and sha256 of the file at `path`, read in 64 kB blocks.
fn digest(path: &Path) -> std::io::Result<(u64, String)> {
    let mut file = std::fs::File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = file.read(&mut buffer)?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
        bytes += n as u64;
    }
    let sha256 = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    Ok((bytes, sha256))
}

impl Manifest {
    /// The manifest of the shard folder `dir`; what is wrong with it, if it cannot be read.
    pub fn read(dir: &Path) -> Result<Self, ShardFileError> {
        let path = dir.join(MANIFEST).display().to_string();
        let text =
            std::fs::read_to_string(dir.join(MANIFEST)).map_err(|e| ShardFileError::Missing {
                path: path.clone(),
                message: e.to_string(),
            })?;
        let manifest: Manifest =
            serde_json::from_str(&text).map_err(|e| ShardFileError::Malformed {
                path: path.clone(),
                message: e.to_string(),
            })?;
        if manifest.format != FORMAT {
            return Err(ShardFileError::Format {
                path,
                found: manifest.format,
            });
        }
        Ok(manifest)
    }

    /// Write the manifest into the shard folder `dir`.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(self).expect("a manifest serialises");
        std::fs::write(dir.join(MANIFEST), text + "\n")
    }

    /// The case `id`'s entry.
    pub fn case(&self, id: &str) -> Option<&CaseEntry> {
        self.cases.iter().find(|c| c.id == id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_vouched_for_by_its_size_and_digest() {
        let dir = std::env::temp_dir().join(format!("ptolife-manifest-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("cycles")).unwrap();
        std::fs::write(dir.join("cycles/a.parquet"), b"abc").unwrap();
        let entry = FileEntry::of(&dir, "cycles/a.parquet").unwrap();
        assert_eq!(entry.bytes, 3);
        assert_eq!(
            entry.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(entry.check(&dir), Ok(()));
        std::fs::write(dir.join("cycles/a.parquet"), b"ab").unwrap();
        assert!(entry
            .check(&dir)
            .unwrap_err()
            .to_string()
            .contains("truncated"));
        std::fs::write(dir.join("cycles/a.parquet"), b"abd").unwrap();
        assert!(entry
            .check(&dir)
            .unwrap_err()
            .to_string()
            .contains("corrupt"));
        std::fs::remove_file(dir.join("cycles/a.parquet")).unwrap();
        assert!(entry
            .check(&dir)
            .unwrap_err()
            .to_string()
            .contains("cannot be read"));
        let manifest = Manifest {
            format: FORMAT.into(),
            ptolife_version: "0.1.0".into(),
            plan_hash: "00".into(),
            shard: ShardIndex::new(1, 3).unwrap(),
            files: vec![entry.clone()],
            cases: vec![CaseEntry {
                id: "m/0".into(),
                timings: StageTimings::default(),
                files: vec![entry],
            }],
        };
        manifest.write(&dir).unwrap();
        assert_eq!(Manifest::read(&dir), Ok(manifest));
        std::fs::write(dir.join(MANIFEST), "{\"format\": 3}").unwrap();
        assert!(Manifest::read(&dir)
            .unwrap_err()
            .to_string()
            .contains("not a shard manifest"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! The staging folder: every output is written beside the output folder and replaces it whole
//! when the run has succeeded.

use super::{io_error, RunError};
use std::path::{Path, PathBuf};

/// A folder beside the output folder that receives every file of the run; [`Staging::commit`]
/// puts it in the output folder's place, and dropping it uncommitted deletes it, so a failed run
/// leaves neither partial files nor a changed output folder.
pub(crate) struct Staging {
    path: PathBuf,
    output: PathBuf,
    committed: bool,
}

impl Staging {
    /// Make the staging folder beside `output`; a folder that cannot be made or written is an
    /// [`RunError::Output`].
    pub(crate) fn new(output: &Path) -> Result<Self, RunError> {
        Self::make(output).map_err(|e| match e {
            RunError::Io { path, source } => RunError::Output { path, source },
            other => other,
        })
    }

    fn make(output: &Path) -> Result<Self, RunError> {
        let name = output
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let parent = output
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent).map_err(io_error(parent))?;
        let path = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if path.exists() {
            std::fs::remove_dir_all(&path).map_err(io_error(&path))?;
        }
        std::fs::create_dir_all(&path).map_err(io_error(&path))?;
        Ok(Self {
            path,
            output: output.to_path_buf(),
            committed: false,
        })
    }

    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Swap the staging folder in for the output folder.
    pub(crate) fn commit(mut self) -> Result<(), RunError> {
        let old = self.path.with_file_name(format!(
            "{}.replaced",
            self.path
                .file_name()
                .expect("named above")
                .to_string_lossy()
        ));
        if self.output.exists() {
            std::fs::rename(&self.output, &old).map_err(io_error(&self.output))?;
        }
        std::fs::rename(&self.path, &self.output).map_err(io_error(&self.output))?;
        self.committed = true;
        if old.exists() {
            std::fs::remove_dir_all(&old).map_err(io_error(&old))?;
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: the run has already failed, and its error is what the user needs.
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

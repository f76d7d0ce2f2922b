//! The run's Rerun stream: opened before anything is simulated, so that a file that cannot be
//! written or a viewer that is not there stops the run as bad input, and closed after the last
//! mode, so that the file is complete before it is put in place.

use super::ownership::check_recording_file;
use super::RunError;
use crate::plan::{Plan, RecordingPlan, RecordingSink, DEFAULT_RECORDING_FILE};
use crate::recording::{blueprint, signal_series, stress_series, RecordedMode, RecordingError};
use ptolife_stages::dynamics::signal::SignalLayout;
use rerun::{RecordingStream, RecordingStreamBuilder, RecordingStreamError};
use std::path::{Component, Path, PathBuf};
use std::time::Duration;

/// How long closing waits for a viewer to take the last data: a viewer that takes longer has
/// stopped reading.
const VIEWER_FLUSH_TIMEOUT: Duration = Duration::from_secs(30);

/// The Rerun version whose viewer reads the recording.
pub(crate) const RERUN_VERSION: &str = "0.36.3";

/// An open recording stream and what closing it involves.
pub(super) struct RecordingSession {
    stream: RecordingStream,
    /// Streamed to a viewer rather than written to a file.
    to_viewer: bool,
    /// A file outside the output folder, written under a temporary name.
    outside: Option<OutsideFile>,
}

/// A recording file outside the output folder: written as `partial`, renamed to `target` when
/// the run has succeeded, and deleted otherwise.
struct OutsideFile {
    partial: PathBuf,
    target: PathBuf,
    /// Replace the target even if it is not a recording.
    force: bool,
}

impl Drop for OutsideFile {
    fn drop(&mut self) {
        // Best effort, and a no-op once renamed: the run has failed, and its error is what the
        // user needs.
        let _ = std::fs::remove_file(&self.partial);
    }
}

impl RecordingSession {
    /// Open the plan's recording: a file in `staging` (which becomes `output`), a file elsewhere
    /// under a temporary name, a spawned viewer (or, without one, the default file) or a running
    /// viewer.
    pub(super) fn open(
        plan: &Plan,
        output: &Path,
        staging: &Path,
        force: bool,
    ) -> Result<Option<Self>, RunError> {
        let Some(recording) = &plan.recording else {
            return Ok(None);
        };
        let modes = recorded_modes(plan);
        let builder = || {
            RecordingStreamBuilder::new("ptolife")
                .with_blueprint(blueprint(&modes))
                .recording_id(recording_id(plan))
                .send_properties(true)
                .recording_name(plan.name.clone())
                // `RERUN=off` in the environment must not silently drop a requested output.
                .enabled(true)
        };
        let session = match &recording.sink {
            RecordingSink::Save(file) => Self::save(builder(), file, output, staging, force)?,
            RecordingSink::Spawn => match builder().spawn() {
                Ok(stream) => Self {
                    stream,
                    to_viewer: true,
                    outside: None,
                },
                Err(e) => {
                    let why = match e {
                        RecordingStreamError::SpawnViewer(
                            rerun::SpawnError::ExecutableNotFoundInPath { .. },
                        ) => format!(
                            "no `rerun` viewer on PATH (pip install rerun-sdk=={RERUN_VERSION})"
                        ),
                        other => other.to_string(),
                    };
                    eprintln!(
                        "rerun: spawn: {why}; saving the recording to {} instead",
                        output.join(DEFAULT_RECORDING_FILE).display()
                    );
                    Self::save(
                        builder(),
                        Path::new(DEFAULT_RECORDING_FILE),
                        output,
                        staging,
                        force,
                    )?
                }
            },
            RecordingSink::Connect(url) => {
                check_viewer(url)?;
                let stream = builder()
                    .connect_grpc_opts(url.clone())
                    .map_err(|e| recording_input(url, e))?;
                Self {
                    stream,
                    to_viewer: true,
                    outside: None,
                }
            }
        };
        session.stream.set_log_time_enabled(false);
        session.stream.set_log_tick_enabled(false);
        Ok(Some(session))
    }

    /// A recording of one mode of `plan` alone, saved to `path` (a shard's, which the merge
    /// puts together; it needs no layout of its own).
    pub(super) fn per_mode(plan: &Plan, path: &Path) -> Result<Self, RunError> {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| recording_input(path, e))?;
        }
        let stream = RecordingStreamBuilder::new("ptolife")
            .recording_id(recording_id(plan))
            .enabled(true)
            .save(path)
            .map_err(|e| recording_input(path, e))?;
        stream.set_log_time_enabled(false);
        stream.set_log_tick_enabled(false);
        Ok(Self {
            stream,
            to_viewer: false,
            outside: None,
        })
    }

    /// Save to `file`: in the staging folder when it is inside the output folder, else under a
    /// temporary name beside its place, which [`check_recording_target`] found free or holding a
    /// recording (or `force`), and which is checked again before the file takes its name.
    fn save(
        builder: RecordingStreamBuilder,
        file: &Path,
        output: &Path,
        staging: &Path,
        force: bool,
    ) -> Result<Self, RunError> {
        let Some(target) = outside_target(file, output) else {
            let path = staging.join(file);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)
                    .map_err(|e| recording_input(output.join(file), e))?;
            }
            let stream = builder
                .save(&path)
                .map_err(|e| recording_input(output.join(file), e))?;
            return Ok(Self {
                stream,
                to_viewer: false,
                outside: None,
            });
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| DEFAULT_RECORDING_FILE.into());
        let partial = target.with_file_name(format!(".{name}.partial-{}", std::process::id()));
        let stream = builder
            .save(&partial)
            .map_err(|e| recording_input(&target, e))?;
        Ok(Self {
            stream,
            to_viewer: false,
            outside: Some(OutsideFile {
                partial,
                target,
                force,
            }),
        })
    }

    /// The stream, to clone into the modes.
    pub(super) fn stream(&self) -> &RecordingStream {
        &self.stream
    }

    /// Send what is buffered and close the stream; a file is complete when this returns. A file
    /// outside the output folder keeps its temporary name until [`ClosedRecording::commit`].
    pub(super) fn close(self) -> Result<ClosedRecording, RunError> {
        let flushed = if self.to_viewer {
            self.stream.flush_with_timeout(VIEWER_FLUSH_TIMEOUT)
        } else {
            self.stream.flush_blocking()
        };
        flushed.map_err(|e| RecordingError::of(format!("sending the last data: {e}")))?;
        // The file's footer is written when the last handle to the stream goes.
        drop(self.stream);
        Ok(ClosedRecording {
            outside: self.outside,
        })
    }
}

/// A closed recording whose file may still wait for its name.
pub(super) struct ClosedRecording {
    outside: Option<OutsideFile>,
}

impl ClosedRecording {
    /// Give a file outside the output folder its name.
    pub(super) fn commit(self) -> Result<(), RunError> {
        if let Some(file) = &self.outside {
            check_recording_file(&file.target, file.force)?;
            std::fs::rename(&file.partial, &file.target).map_err(|source| RunError::Io {
                path: file.target.display().to_string(),
                source,
            })?;
        }
        Ok(())
    }
}

/// Where the recording's `file` goes when it is outside the output folder `output`: an absolute
/// path, or a relative one that leaves the folder with `..`.
fn outside_target(file: &Path, output: &Path) -> Option<PathBuf> {
    let inside = file.is_relative() && file.components().all(|c| c != Component::ParentDir);
    (!inside).then(|| {
        if file.is_relative() {
            output.join(file)
        } else {
            file.to_path_buf()
        }
    })
}

/// Whether `plan`'s recording, saved outside the output folder `output`, may replace what is at
/// its place: checked before anything of the run is made.
pub(crate) fn check_recording_target(
    plan: &Plan,
    output: &Path,
    force: bool,
) -> Result<(), RunError> {
    match &plan.recording {
        Some(RecordingPlan {
            sink: RecordingSink::Save(file),
            ..
        }) => outside_target(file, output).map_or(Ok(()), |t| check_recording_file(&t, force)),
        _ => Ok(()),
    }
}

/// What the recording holds of each mode, for its layout.
fn recorded_modes(plan: &Plan) -> Vec<RecordedMode> {
    plan.modes
        .iter()
        .map(|m| {
            let driveline = m.model.driveline();
            RecordedMode {
                mode_id: m.mode.id.clone(),
                signals: signal_series(&SignalLayout::of(&m.model)),
                loaded_meshes: m
                    .loaded_meshes()
                    .iter()
                    .map(|&i| driveline.meshes[i].name.clone())
                    .collect(),
                stresses: plan
                    .stages
                    .tooth_stress
                    .then(|| stress_series(&m.histories.histories)),
                rainflow: plan.stages.damage,
            }
        })
        .collect()
}

/// The same pipeline resolved the same way gives the same recording id, so a viewer shows a
/// rerun of it as the same recording.
fn recording_id(plan: &Plan) -> String {
    // FNV-1a: stable across Rust versions, unlike the standard library's hasher.
    let hash = plan
        .resolved_yaml()
        .bytes()
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
    format!("ptolife-{}-{hash:016x}", plan.name)
}

fn recording_input(path: impl AsRef<Path>, e: impl std::fmt::Display) -> RunError {
    RunError::RecordingInput {
        target: path.as_ref().display().to_string(),
        message: e.to_string(),
    }
}

/// A viewer must be listening at `url` before the run starts: the stream itself would keep
/// retrying in the background and drop the data without a word.
fn check_viewer(url: &str) -> Result<(), RunError> {
    let unreachable = |message: String| RunError::RecordingInput {
        target: url.to_string(),
        message,
    };
    let authority = url
        .split_once("://")
        .map(|(_, rest)| rest.split('/').next().unwrap_or(rest))
        .ok_or_else(|| unreachable("expected scheme://host:port/proxy".into()))?;
    let address = if authority.contains(':') {
        authority.to_string()
    } else {
        format!("{authority}:{}", rerun::DEFAULT_SERVER_PORT)
    };
    let addresses: Vec<std::net::SocketAddr> = std::net::ToSocketAddrs::to_socket_addrs(&address)
        .map_err(|e| unreachable(format!("cannot resolve {address}: {e}")))?
        .collect();
    let reachable = addresses
        .iter()
        .any(|a| std::net::TcpStream::connect_timeout(a, Duration::from_secs(2)).is_ok());
    if reachable {
        Ok(())
    } else {
        Err(unreachable(format!(
            "no viewer listens at {address}; start one with `rerun` (pip install \
             rerun-sdk=={RERUN_VERSION}) or use `rerun: {{save: recording.rrd}}`"
        )))
    }
}

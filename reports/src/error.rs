//! Why a table could not be built or written, for every table of the crate.

use polars::prelude::PolarsError;

/// Why a table could not be built or written.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// Building the DataFrame or encoding it failed.
    #[error("table {table}: {source}")]
    Polars {
        /// Which table.
        table: String,
        /// The polars error.
        source: PolarsError,
    },
    /// The file could not be created.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// The error of building or encoding `table`.
pub(crate) fn polars_error(table: &str) -> impl FnOnce(PolarsError) -> TableError + '_ {
    move |source| TableError::Polars {
        table: table.into(),
        source,
    }
}

//! `ptolife-reports` owns how results are laid out for people and for data tools: the
//! per-drive-mode summary, the damage, duty-cycle and rainflow-cycle tables, the mesh-stiffness and
//! signal tables as polars DataFrames written to Parquet and CSV, the terminal tables, and the
//! paper-versus-ptolife comparison, and the design-review report. It runs nothing and decides nothing about where files go or
//! when: the pipeline hands it rows and paths.
//!
//! Main types: [`SummaryRow`] with [`summary_frame`] and [`summary_text`], [`DamageRow`] with
//! [`damage_frame`], [`RatingRow`] with [`rating_frame`], [`duty_cycle_frame`] and
//! [`duty_cycle_text`] (of the fatigue code's `GearDutyCycle`),
//! [`CycleColumns`] with [`cycles_frame`], [`SpectraColumns`] with [`spectra_frame`],
//! [`signals_frame`] and [`SignalsWriter`] (signals streamed to Parquet block by block),
//! [`ParquetStream`] (any table written frame by frame),
//! [`mesh_stiffness_frame`], [`StageTimings`] with [`timings_frame`], [`write_parquet`],
//! [`write_csv`], [`read_columns`] (columns of a CSV or Parquet file), [`ComparisonTable`],
//! [`columns`] (the reference of every table's columns), [`ReportInput`] with [`write_report`] (`report.html` and `report.md`, figures from
//! [`figures`]), [`VariantRow`] with [`variants_frame`] and [`write_variants_report`] (designs
//! side by side).

#![warn(missing_docs)]

pub mod columns;
mod comparison;
mod dynamic_factor;
mod error;
mod fatigue;
pub mod figures;
mod natural_modes;
pub mod paper;
mod report;
mod schematic;
pub mod study_figures;
mod tables;
mod terminal;
mod variants;
mod verdict;

pub use comparison::ComparisonTable;
pub use error::TableError;
pub use fatigue::{
    cycles_frame, damage_frame, duty_cycle_frame, rating_frame, spectra_frame, CycleColumns,
    DamageColumns, DamageRow, RatingRow, SpectraColumns, StressColumns,
};
pub use report::{
    write_report, LimitingSpectrum, ModeTraces, RainflowFigure, ReportError, ReportInput,
};
pub use tables::{
    mesh_stiffness_frame, natural_modes_frame, read_column, read_columns, signals_frame,
    summary_frame, summary_numbers, timings_frame, write_csv, write_parquet, ColumnError,
    ForceColumns, GearColumns, LoadedMeshColumns, MeshStiffnessCurve, ParquetStream, PositionModes,
    SignalsWriter, StageTimings, SummaryRow, VibrationColumns, FILE_NETWORK,
};
pub use terminal::{duty_cycle_text, summary_text};
pub use variants::{
    sensitivity_frame, uncertainty_frame, variant_rows, variant_verdicts, variants_frame,
    write_variants_report, SensitivityRow, UncertaintyRow, VariantOutcome, VariantRow,
    VariantsReport,
};
pub use verdict::headline as verdict_headline;

//! The paper's published values the report and the validation compare with: Shao et al. (2022),
//! Tables 3 and 4, simulated and tested columns, 1000 position, group 6
//! (`reference/table3_*.csv`, `reference/table4_*.csv`).

/// The drive mode of the paper's Tables 3 and 4.
pub const PAPER_MODE: &str = "pto1000-g06";

/// One gear's row of Table 3 \[g\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table3Row {
    /// `gear2` (pinion) or `gear4` (wheel).
    pub gear: &'static str,
    /// Maximum lateral amplitude.
    pub lateral_max_g: f64,
    /// Maximum vertical amplitude.
    pub vertical_max_g: f64,
    /// Lateral standard deviation.
    pub lateral_std_g: f64,
    /// Vertical standard deviation.
    pub vertical_std_g: f64,
}

/// Table 3, simulated columns.
pub const TABLE3_SIMULATED: [Table3Row; 2] = [
    Table3Row {
        gear: "gear2",
        lateral_max_g: 49.18,
        vertical_max_g: 24.66,
        lateral_std_g: 4.55,
        vertical_std_g: 2.73,
    },
    Table3Row {
        gear: "gear4",
        lateral_max_g: 40.33,
        vertical_max_g: 20.20,
        lateral_std_g: 5.76,
        vertical_std_g: 3.45,
    },
];

/// Table 3, tested columns: one sensor per direction on the gearbox housing, so one row stands for
/// both gears.
pub const TABLE3_TESTED: Table3Row = Table3Row {
    gear: "housing",
    lateral_max_g: 54.98,
    vertical_max_g: 24.14,
    lateral_std_g: 10.42,
    vertical_std_g: 7.06,
};

/// Table 4, simulated spectrum peaks of the lateral vibration at fm … 4fm \[Hz\].
pub const TABLE4_SIMULATED_HZ: [f64; 4] = [683.0, 1367.0, 2050.0, 2733.0];

//! Drive modes: a gear position with the PTO speed and torque it runs at, and the 24 modes of the
//! paper's Table 5.

use ptolife_stages::dynamics::speed::rpm_to_rad_per_s;
use ptolife_stages::parameter::{positive, InvalidParameter};

ptolife_stages::vocabulary! {
    /// The fields of a [`DriveMode`] that its validation checks.
    pub enum DriveModeField ("drive mode field") {
        /// [`DriveMode::pto_speed_rpm`].
        PtoSpeed = "pto_speed_rpm",
        /// [`DriveMode::pto_torque_nm`].
        PtoTorque = "pto_torque_nm",
    }
}

/// A bad drive mode.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("drive mode {id}: {source}")]
#[non_exhaustive]
pub struct DriveModeError {
    /// The mode's id.
    pub id: String,
    /// The field that is wrong, and why.
    pub source: InvalidParameter<DriveModeField>,
}

/// One operating point of the PTO.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveMode {
    /// Identifier, `pto540-g01` … `pto1000-g12` for Table 5.
    pub id: String,
    /// The id of the driveline's gear position it runs in.
    pub gear_position: String,
    /// Table 5 group number (1–12), if the mode comes from Table 5.
    pub group: Option<u32>,
    /// PTO shaft speed \[r/min\].
    pub pto_speed_rpm: f64,
    /// PTO shaft torque \[N·m\].
    pub pto_torque_nm: f64,
}

impl DriveMode {
    /// Check that speed and torque are finite and positive.
    pub fn validate(&self) -> Result<(), DriveModeError> {
        let error = |source| DriveModeError {
            id: self.id.clone(),
            source,
        };
        positive(DriveModeField::PtoSpeed, self.pto_speed_rpm).map_err(error)?;
        positive(DriveModeField::PtoTorque, self.pto_torque_nm).map_err(error)
    }

    /// PTO speed \[rad/s\].
    pub fn pto_speed_rad_per_s(&self) -> f64 {
        rpm_to_rad_per_s(self.pto_speed_rpm)
    }

    /// Engine speed through a gearbox of speed ratio `ratio` (engine / PTO) \[rad/s\].
    pub fn engine_speed_rad_per_s(&self, ratio: f64) -> f64 {
        self.pto_speed_rad_per_s() * ratio
    }

    /// Engine torque = PTO torque / ratio (paper §2.2.1: 784 N·m at 1460 N·m in the 1000 position).
    pub fn engine_torque_nm(&self, ratio: f64) -> f64 {
        self.pto_torque_nm / ratio
    }

    /// PTO power \[W\].
    pub fn power_w(&self) -> f64 {
        self.pto_torque_nm * self.pto_speed_rad_per_s()
    }
}

/// Table 5 of Shao et al. (2022): group, 540 position speed and torque, 1000 position speed and
/// torque. About 153 kW in every row.
const TABLE5: [(u32, f64, f64, f64, f64); 12] = [
    (1, 490.0, 2980.0, 950.0, 1537.0),
    (2, 500.0, 2920.0, 960.0, 1521.0),
    (3, 510.0, 2863.0, 970.0, 1505.0),
    (4, 520.0, 2808.0, 980.0, 1490.0),
    (5, 530.0, 2755.0, 990.0, 1475.0),
    (6, 540.0, 2704.0, 1000.0, 1460.0),
    (7, 550.0, 2655.0, 1100.0, 1327.0),
    (8, 560.0, 2607.0, 1200.0, 1217.0),
    (9, 570.0, 2561.0, 1300.0, 1123.0),
    (10, 580.0, 2517.0, 1400.0, 1043.0),
    (11, 590.0, 2475.0, 1500.0, 973.0),
    (12, 600.0, 2433.0, 1600.0, 913.0),
];

/// The 24 drive modes of Table 5: the twelve groups of the 540 position, then of the 1000
/// position, in the `shao2022` network's positions `pto540` and `pto1000`.
pub fn table5() -> Vec<DriveMode> {
    let mode = |position: &str, group: u32, speed, torque| DriveMode {
        id: format!("{position}-g{group:02}"),
        gear_position: position.to_string(),
        group: Some(group),
        pto_speed_rpm: speed,
        pto_torque_nm: torque,
    };
    let p540 = TABLE5
        .iter()
        .map(|&(g, s, t, _, _)| mode("pto540", g, s, t));
    let p1000 = TABLE5
        .iter()
        .map(|&(g, _, _, s, t)| mode("pto1000", g, s, t));
    p540.chain(p1000).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn table5_has_24_modes_of_about_153_kw() {
        let modes = table5();
        assert_eq!(modes.len(), 24);
        assert_eq!(modes[0].id, "pto540-g01");
        assert_eq!(modes[23].id, "pto1000-g12");
        for m in &modes {
            m.validate().unwrap();
            // Table 5's note: about 153 kW in every row (the rows are rounded to 1 r/min, 1 N·m).
            assert_relative_eq!(m.power_w(), 153e3, max_relative = 0.015);
        }
    }

    #[test]
    fn group6_engine_torque_is_784_nm() {
        let m = table5()
            .into_iter()
            .find(|m| m.id == "pto1000-g06")
            .unwrap();
        assert_relative_eq!(m.engine_torque_nm(41.0 / 22.0), 783.4, max_relative = 1e-3);
    }

    #[test]
    fn non_positive_speed_is_rejected_by_name() {
        let mut m = table5().remove(0);
        m.pto_speed_rpm = f64::NAN;
        assert_eq!(
            m.validate().unwrap_err().source.field,
            DriveModeField::PtoSpeed
        );
        let mut m = table5().remove(0);
        m.pto_torque_nm = 0.0;
        assert_eq!(
            m.validate().unwrap_err().source.field,
            DriveModeField::PtoTorque
        );
    }
}

//! The units a measured record's columns may be given in, as factors to SI.

use ptolife_stages::dynamics::speed::rpm_to_rad_per_s;
/// Spellings are compared without spaces and with `·`, `*` and `.` alike, so `N·m`, `N*m`,
/// `N.m`, `N m` and `Nm` are one unit.
fn normalised(unit: &str) -> String {
    unit.chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| {
            if matches!(c, '·' | '*' | '.' | '⋅') {
                '·'
            } else {
                c
            }
        })
        .collect::<String>()
        .replace("N·m", "Nm")
        .replace("lbf·ft", "lbfft")
        .replace("ft·lbf", "lbfft")
}

/// A unit that is not one of a quantity's.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "unit `{unit}` is not a {quantity} unit ptolife knows; expected one of {}",
    expected.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
)]
pub struct UnknownUnit {
    /// The unit given.
    pub unit: String,
    /// What it measures.
    pub quantity: &'static str,
    /// The units there are.
    pub expected: Vec<&'static str>,
}

fn factor(
    unit: &str,
    known: &[(&'static str, f64)],
    quantity: &'static str,
) -> Result<f64, UnknownUnit> {
    let key = normalised(unit);
    known
        .iter()
        .find(|(name, _)| normalised(name) == key)
        .map(|&(_, f)| f)
        .ok_or_else(|| UnknownUnit {
            unit: unit.to_string(),
            quantity,
            expected: known.iter().map(|(n, _)| *n).collect(),
        })
}

/// Seconds per unit of time.
pub fn time_s(unit: &str) -> Result<f64, UnknownUnit> {
    factor(unit, &[("s", 1.0), ("ms", 1e-3), ("min", 60.0)], "time")
}

/// N·m per unit of torque.
pub fn torque_nm(unit: &str) -> Result<f64, UnknownUnit> {
    factor(
        unit,
        &[
            ("N·m", 1.0),
            ("kN·m", 1e3),
            // 1 lbf = 4.448 221 615 N (exact by definition), 1 ft = 0.3048 m.
            ("lbf·ft", 4.448_221_615_260_5 * 0.3048),
        ],
        "torque",
    )
}

/// rad/s per unit of rotational speed.
pub fn speed_rad_per_s(unit: &str) -> Result<f64, UnknownUnit> {
    let rpm = rpm_to_rad_per_s(1.0);
    factor(
        unit,
        &[
            ("rpm", rpm),
            ("r/min", rpm),
            ("1/min", rpm),
            ("rad/s", 1.0),
            ("Hz", std::f64::consts::TAU),
        ],
        "speed",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_of_one_unit_agree_and_unknown_units_are_listed() {
        for spelling in ["N·m", "N*m", "Nm", "N m", "N.m"] {
            assert_eq!(torque_nm(spelling), Ok(1.0), "{spelling}");
        }
        assert_eq!(torque_nm("kNm"), Ok(1000.0));
        assert!((torque_nm("ft·lbf").unwrap() - 1.355_818).abs() < 1e-6);
        assert!((speed_rad_per_s("r/min").unwrap() * 540.0 - 56.548_668).abs() < 1e-6);
        assert_eq!(time_s("ms"), Ok(1e-3));
        let e = torque_nm("kgf").unwrap_err();
        assert_eq!((e.unit.as_str(), e.quantity), ("kgf", "torque"));
        let e = e.to_string();
        assert!(e.contains("`kgf`") && e.contains("`N·m`"), "{e}");
        assert!(speed_rad_per_s("deg/s").is_err());
    }
}

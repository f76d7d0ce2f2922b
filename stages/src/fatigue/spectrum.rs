//! The cumulative stress spectrum of a tooth, as ISO 6336-6 and the FKM guideline present a load
//! collective: at each stress level, the cycles with a range of at least that level.

/// Cumulative stress spectrum: at each of `levels` rising stress ranges, the cycles with a range
/// of at least that level (the ISO 6336-6 / FKM presentation, counts falling with the level).
pub fn cumulative_spectrum(spectrum: &[(f64, f64)], levels: &[f64]) -> Vec<f64> {
    let mut sorted: Vec<(f64, f64)> = spectrum.to_vec();
    sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![0.0; levels.len()];
    let mut above = 0.0;
    let mut next = 0;
    for (i, &level) in levels.iter().enumerate().rev() {
        while next < sorted.len() && sorted[next].0 >= level {
            above += sorted[next].1;
            next += 1;
        }
        out[i] = above;
    }
    out
}

/// Classes of the cumulative stress spectra the tables and the report show: levels in equal steps
/// from zero to the largest range, one more level than classes.
pub const CUMULATIVE_CLASSES: u32 = 64;

/// The cumulative spectrum of `spectrum` ((stress range \[Pa\], count) pairs), each count times
/// `scale`, at the [`CUMULATIVE_CLASSES`] + 1 levels from zero to its largest range: (level
/// \[MPa\], cycles with at least that range).
pub fn cumulative_levels_mpa(spectrum: &[(f64, f64)], scale: f64) -> Vec<(f64, f64)> {
    let top = spectrum.iter().map(|s| s.0).fold(0.0, f64::max) * 1e-6;
    let levels: Vec<f64> = (0..=CUMULATIVE_CLASSES)
        .map(|i| top * f64::from(i) / f64::from(CUMULATIVE_CLASSES))
        .collect();
    let mpa: Vec<(f64, f64)> = spectrum
        .iter()
        .map(|&(s, n)| (s * 1e-6, n * scale))
        .collect();
    let counts = cumulative_spectrum(&mpa, &levels);
    levels.into_iter().zip(counts).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cumulative_spectrum_counts_ranges_at_or_above_each_level() {
        let spectrum = [(100.0, 1.0), (50.0, 2.0), (50.0, 0.5), (10.0, 4.0)];
        let levels = [0.0, 10.0, 50.0, 75.0, 100.0, 150.0];
        assert_eq!(
            cumulative_spectrum(&spectrum, &levels),
            vec![7.5, 7.5, 3.5, 1.0, 1.0, 0.0]
        );
    }
}

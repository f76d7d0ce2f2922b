//! The paper-versus-ptolife comparison table (Markdown) that the validation prints and
//! `docs/validation.md` records.

/// A table of quantities with the paper's value beside ptolife's and their ratio.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ComparisonTable {
    rows: Vec<(String, f64, f64)>,
}

impl ComparisonTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a row: what is compared (with its unit), the paper's value, ptolife's value.
    pub fn row(&mut self, quantity: impl Into<String>, paper: f64, ptolife: f64) -> &mut Self {
        self.rows.push((quantity.into(), paper, ptolife));
        self
    }

    /// The rows as `(quantity, paper, ptolife, ptolife / paper)`.
    pub fn rows(&self) -> impl Iterator<Item = (&str, f64, f64, f64)> {
        self.rows
            .iter()
            .map(|(q, p, v)| (q.as_str(), *p, *v, v / p))
    }

    /// The table in Markdown, values to four significant figures.
    pub fn to_markdown(&self) -> String {
        let mut out = String::from(
            "| quantity | paper | ptolife | ptolife / paper |\n|---|---:|---:|---:|\n",
        );
        for (q, p, v, r) in self.rows() {
            out.push_str(&format!("| {q} | {p:.4} | {v:.4} | {r:.3} |\n"));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_has_one_line_per_row_with_the_ratio() {
        let mut t = ComparisonTable::new();
        t.row("gear 2 lateral std (g)", 4.55, 9.1);
        let md = t.to_markdown();
        assert_eq!(md.lines().count(), 3);
        assert!(
            md.contains("| gear 2 lateral std (g) | 4.5500 | 9.1000 | 2.000 |"),
            "{md}"
        );
    }
}

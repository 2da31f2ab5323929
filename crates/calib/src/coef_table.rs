//! The coefficient table as R prints it (Estimate, Std. Error, z value, Pr(>|z|), stars).

use crate::logit::Coefficient;

/// R's significance stars for a p-value.
pub fn stars(p: f64) -> &'static str {
    match p {
        p if p < 0.001 => "***",
        p if p < 0.01 => "**",
        p if p < 0.05 => "*",
        p if p < 0.1 => ".",
        _ => "",
    }
}

/// A p-value the way R's `format.pval` shows it: below 2e-16 as `< 2e-16`.
pub fn format_p(p: f64) -> String {
    if p < 2e-16 {
        "< 2e-16".to_string()
    } else if p < 1e-4 {
        // Rust writes 1.22e-5, R 1.22e-05.
        let t = format!("{p:.2e}");
        match t.split_once("e-") {
            Some((m, e)) if e.len() == 1 => format!("{m}e-0{e}"),
            _ => t,
        }
    } else {
        format!("{p:.6}")
    }
}

/// The table, one line per coefficient, followed by the legend of the stars.
pub fn coefficient_table(coefs: &[Coefficient]) -> String {
    let w = coefs
        .iter()
        .map(|c| c.term.len())
        .max()
        .unwrap_or(0)
        .max(11);
    let mut s = format!(
        "{:w$} {:>13} {:>12} {:>9} {:>10}\n",
        "", "Estimate", "Std. Error", "z value", "Pr(>|z|)"
    );
    for c in coefs {
        s += &format!(
            "{:w$} {:>13.6} {:>12.6} {:>9.3} {:>10} {}\n",
            c.term,
            c.estimate,
            c.std_error,
            c.z,
            format_p(c.p),
            stars(c.p)
        );
    }
    s += "---\nSignif. codes:  0 '***' 0.001 '**' 0.01 '*' 0.05 '.' 0.1 ' ' 1\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_formatting_and_stars_follow_r() {
        assert_eq!(format_p(1e-20), "< 2e-16");
        assert_eq!(format_p(0.000102), "0.000102");
        assert_eq!(format_p(4.02e-5), "4.02e-05");
        assert_eq!(format_p(6.31e-14), "6.31e-14");
        assert_eq!(stars(0.000102), "***");
        assert_eq!(stars(0.0088), "**");
        assert_eq!(stars(0.0477), "*");
        assert_eq!(stars(0.062), ".");
        assert_eq!(stars(0.27), "");
    }
}

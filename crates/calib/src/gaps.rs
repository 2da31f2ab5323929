//! The four gap types of METHOD.md §3 (lead/lag gap given risk status 0/1): fit the five
//! families to each, keep the lowest AIC, compare with the dissertation's Table 3.3.
//!
//! Input table (CSV, one row per recorded gap; other columns are ignored):
//!
//! | column | meaning |
//! |---|---|
//! | `side` | `lead` or `lag` |
//! | `gap` | bumper-to-bumper gap, m (may be negative for an overlap) |
//! | `risk_status` | `0` or `1`, the TTC-based risk status at that time step |

use std::fmt;

use serde::Serialize;

use crate::dist::{Dist, Family, FamilyFit, best, fit_all};
use crate::error::TableError;
use crate::table::Table;

/// Side of the AV the gap is measured on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Gap to the lead vehicle in the target lane.
    Lead,
    /// Gap to the lag vehicle in the target lane.
    Lag,
}

impl Side {
    /// `lead` or `lag`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Lead => "lead",
            Side::Lag => "lag",
        }
    }
}

/// One recorded gap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapRecord {
    /// Side.
    pub side: Side,
    /// Gap, m.
    pub gap: f64,
    /// Risk status, 0 or 1.
    pub risk_status: u8,
}

/// The dissertation's Table 3.3 (METHOD.md §3): (side, risk status, fitted distribution).
pub const TABLE_3_3: [(Side, u8, Dist); 4] = [
    (
        Side::Lead,
        0,
        Dist::Weibull {
            shape: 1.610,
            scale: 49.766,
        },
    ),
    (
        Side::Lead,
        1,
        Dist::Uniform {
            min: -4.997,
            max: 52.100,
        },
    ),
    (
        Side::Lag,
        0,
        Dist::Gamma {
            shape: 3.821,
            rate: 0.067,
        },
    ),
    (
        Side::Lag,
        1,
        Dist::Weibull {
            shape: 1.178,
            scale: 15.061,
        },
    ),
];

/// Table 3.3's distribution evaluated on our gaps of the same type.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReferenceCheck {
    /// The dissertation's distribution.
    pub dist: Dist,
    /// Mean log-density of our gaps that lie in its support (`None` if none do).
    pub mean_log_lik: Option<f64>,
    /// Our gaps outside its support (density 0).
    pub outside_support: usize,
}

/// Fits for one gap type.
#[derive(Debug, Clone, Serialize)]
pub struct GapTypeFit {
    /// Side.
    pub side: Side,
    /// Risk status.
    pub risk_status: u8,
    /// Gaps of this type.
    pub n: usize,
    /// One entry per family.
    pub fits: Vec<FamilyFit>,
    /// The family with the lowest AIC, if any fitted.
    pub best: Option<Dist>,
    /// Mean log-likelihood per gap of the chosen fit.
    pub best_mean_log_lik: Option<f64>,
    /// Table 3.3's choice for this type, evaluated on our gaps.
    pub reference: ReferenceCheck,
}

/// Fits for the four gap types, in Table 3.3's order.
#[derive(Debug, Clone, Serialize)]
pub struct GapFits {
    /// Lead/0, lead/1, lag/0, lag/1.
    pub types: Vec<GapTypeFit>,
}

/// Reads the gap table (`side`, `gap`, `risk_status`).
pub fn read_gaps(table: &Table) -> Result<Vec<GapRecord>, TableError> {
    let sides = table.labels("side")?;
    let gaps = table.numeric("gap")?;
    let status = table.binary("risk_status")?;
    sides
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let side = match s.to_ascii_lowercase().as_str() {
                "lead" => Side::Lead,
                "lag" => Side::Lag,
                _ => {
                    return Err(TableError::BadValue {
                        path: table.path().to_string(),
                        line: table.line(i),
                        column: "side".into(),
                        message: format!("`{s}` is not `lead` or `lag`"),
                    });
                }
            };
            Ok(GapRecord {
                side,
                gap: gaps[i],
                risk_status: u8::from(status[i] == 1.0),
            })
        })
        .collect()
}

/// Fits every family to every gap type.
pub fn fit_gaps(records: &[GapRecord]) -> GapFits {
    let types = TABLE_3_3
        .iter()
        .map(|&(side, risk_status, reference)| {
            let xs: Vec<f64> = records
                .iter()
                .filter(|r| r.side == side && r.risk_status == risk_status)
                .map(|r| r.gap)
                .collect();
            let fits = fit_all(&xs);
            let chosen = best(&fits).cloned();
            let (best, best_mean_log_lik) = match chosen {
                Some(FamilyFit::Fitted { dist, log_lik, .. }) => {
                    (Some(dist), Some(log_lik / xs.len() as f64))
                }
                _ => (None, None),
            };
            let inside: Vec<f64> = xs
                .iter()
                .map(|&x| reference.ln_pdf(x))
                .filter(|l| l.is_finite())
                .collect();
            let reference = ReferenceCheck {
                dist: reference,
                mean_log_lik: (!inside.is_empty())
                    .then(|| inside.iter().sum::<f64>() / inside.len() as f64),
                outside_support: xs.len() - inside.len(),
            };
            GapTypeFit {
                side,
                risk_status,
                n: xs.len(),
                fits,
                best,
                best_mean_log_lik,
                reference,
            }
        })
        .collect();
    GapFits { types }
}

fn dist_text(d: &Dist) -> String {
    let [(a, x), (b, y)] = d.params();
    format!("{} ({a} {x:.3}, {b} {y:.3})", d.family().name())
}

impl fmt::Display for GapFits {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Gap distributions by maximum likelihood; the lowest AIC is kept (marked *)."
        )?;
        for t in &self.types {
            writeln!(f)?;
            writeln!(
                f,
                "{} gap | risk status {}   (n = {})",
                t.side.name(),
                t.risk_status,
                t.n
            )?;
            writeln!(
                f,
                "  {:<10} {:>26} {:>26} {:>14} {:>14}",
                "family", "parameter 1", "parameter 2", "logLik", "AIC"
            )?;
            for fit in &t.fits {
                match fit {
                    FamilyFit::Fitted { dist, log_lik, aic } => {
                        let [(a, x), (b, y)] = dist.params();
                        let mark = if t.best.as_ref() == Some(dist) {
                            "*"
                        } else {
                            " "
                        };
                        writeln!(
                            f,
                            "{mark} {:<10} {:>26} {:>26} {:>14.3} {:>14.3}",
                            dist.family().name(),
                            format!("{a} {x:.4}"),
                            format!("{b} {y:.4}"),
                            log_lik,
                            aic
                        )?;
                    }
                    FamilyFit::NotApplicable { family, reason } => {
                        writeln!(f, "  {:<10} not applicable: {reason}", family.name())?;
                    }
                }
            }
            match &t.best {
                Some(d) => writeln!(f, "  chosen:     {}", dist_text(d))?,
                None => writeln!(f, "  chosen:     none (no family could be fitted)")?,
            }
            writeln!(f, "  Table 3.3:  {}", dist_text(&t.reference.dist))?;
            let same = t.best.map(|d| d.family()) == Some(t.reference.dist.family());
            writeln!(
                f,
                "  same family as Table 3.3: {}",
                if same { "yes" } else { "no" }
            )?;
            if let Some(ours) = t.best_mean_log_lik {
                write!(f, "  mean logLik per gap: ours {ours:.4}")?;
                match t.reference.mean_log_lik {
                    Some(r) => write!(f, ", Table 3.3 {r:.4}")?,
                    None => write!(f, ", Table 3.3 n/a")?,
                }
                if t.reference.outside_support > 0 {
                    write!(
                        f,
                        " ({} gap(s) outside Table 3.3's support, density 0)",
                        t.reference.outside_support
                    )?;
                }
                writeln!(f)?;
            }
        }
        Ok(())
    }
}

impl GapTypeFit {
    /// Our fit in a given family, if it was fitted.
    pub fn fit_of(&self, family: Family) -> Option<&FamilyFit> {
        self.fits
            .iter()
            .find(|f| f.family() == family && matches!(f, FamilyFit::Fitted { .. }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_splits_the_four_types() {
        let csv = "side,gap,risk_status,t\nlead,10,0,0\nlead,20,0,1\nlead,35,0,2\nlead,-1,1,3\nlead,4,1,4\n\
                   lag,12,0,5\nlag,30,0,6\nlag,44,0,7\nlag,3,1,8\nlag,7,1,9\nlag,2.5,1,10\n";
        let t = Table::from_reader("g.csv", csv.as_bytes()).unwrap();
        let recs = read_gaps(&t).unwrap();
        let fits = fit_gaps(&recs);
        assert_eq!(
            fits.types.iter().map(|t| t.n).collect::<Vec<_>>(),
            vec![3, 2, 3, 3]
        );
        // Lead/1 holds a negative gap: only uniform and normal apply.
        let lead1 = &fits.types[1];
        assert!(lead1.fit_of(Family::Weibull).is_none() && lead1.fit_of(Family::Normal).is_some());
        assert!(matches!(
            lead1.best.map(|d| d.family()),
            Some(Family::Uniform | Family::Normal)
        ));
        let text = fits.to_string();
        assert!(
            text.contains("lag gap | risk status 1   (n = 3)")
                && text.contains("Table 3.3:  gamma"),
            "{text}"
        );
    }

    #[test]
    fn bad_side_names_the_line() {
        let t = Table::from_reader(
            "g.csv",
            "side,gap,risk_status\nlead,1,0\nfront,2,1\n".as_bytes(),
        )
        .unwrap();
        let e = read_gaps(&t).unwrap_err().to_string();
        assert_eq!(
            e,
            "g.csv: line 3, column `side`: `front` is not `lead` or `lag`"
        );
    }

    #[test]
    fn reference_counts_gaps_outside_its_support() {
        let recs: Vec<GapRecord> = [-6.0, 1.0, 60.0, 20.0]
            .iter()
            .map(|&gap| GapRecord {
                side: Side::Lead,
                gap,
                risk_status: 1,
            })
            .collect();
        let fits = fit_gaps(&recs);
        let r = fits.types[1].reference;
        assert_eq!(r.outside_support, 2);
        assert!((r.mean_log_lik.unwrap() + (52.1f64 + 4.997).ln()).abs() < 1e-12);
    }
}

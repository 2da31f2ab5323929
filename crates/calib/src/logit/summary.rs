//! Text report of a logistic-regression fit, laid out like R's `summary.glm`.

use std::fmt;

use super::{LogitFit, LogitStatus, Separation};
use crate::coef_table::coefficient_table;

impl fmt::Display for LogitFit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Logistic regression (binomial, logit link), fitted by IRLS"
        )?;
        writeln!(
            f,
            "Response: {}    Number of obs: {}",
            self.response, self.n
        )?;
        writeln!(f, "Status: {}", status_text(self.status))?;
        if let Separation::Complete { direction } | Separation::QuasiComplete { direction } =
            &self.separation
        {
            writeln!(f, "Separating direction (terms with non-zero weight):")?;
            for (t, d) in self.terms.iter().zip(direction) {
                if *d != 0.0 {
                    writeln!(f, "  {t:<20} {d:+.6}")?;
                }
            }
            writeln!(
                f,
                "The maximum-likelihood estimates do not exist (they diverge along this direction)."
            )?;
        }
        if let Separation::Undetermined { solver_status } = &self.separation {
            writeln!(
                f,
                "Separation check undetermined (LP solver: {solver_status})"
            )?;
        }
        writeln!(f)?;
        if let Some(r) = &self.deviance_residuals {
            writeln!(f, "Deviance Residuals:")?;
            write!(f, "{r}")?;
            writeln!(f)?;
        }
        if let Some(c) = &self.coefficients {
            writeln!(f, "Coefficients:")?;
            write!(f, "{}", coefficient_table(c))?;
            writeln!(f)?;
            writeln!(
                f,
                "(Dispersion parameter for binomial family taken to be 1)"
            )?;
            writeln!(f)?;
        }
        writeln!(
            f,
            "    Null deviance: {:.4}  on {}  degrees of freedom",
            self.null_deviance, self.df_null
        )?;
        match self.residual_deviance {
            Some(d) => writeln!(
                f,
                "Residual deviance: {:.4}  on {}  degrees of freedom",
                d, self.df_residual
            )?,
            None => writeln!(
                f,
                "Residual deviance: not available ({})",
                status_text(self.status)
            )?,
        }
        match self.aic {
            Some(a) => writeln!(f, "AIC: {a:.4}")?,
            None => writeln!(f, "AIC: not available")?,
        }
        writeln!(f)?;
        writeln!(
            f,
            "Number of Fisher Scoring iterations: {}",
            self.iterations
        )
    }
}

/// Human-readable status.
pub fn status_text(s: LogitStatus) -> &'static str {
    match s {
        LogitStatus::Converged => "converged",
        LogitStatus::CompleteSeparation => "complete separation",
        LogitStatus::QuasiCompleteSeparation => "quasi-complete separation",
        LogitStatus::NotConverged => "IRLS did not converge within the iteration limit",
    }
}

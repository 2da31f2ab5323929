//! Text report of a GLMM fit, laid out like lme4's `summary(glmer(...))`.

use std::fmt;

use super::{GlmmFit, GlmmStatus};
use crate::coef_table::coefficient_table;

impl fmt::Display for GlmmFit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Generalized linear mixed model fit by maximum likelihood (Laplace Approximation)"
        )?;
        writeln!(f, " Family: binomial  ( logit )")?;
        let rhs: Vec<&str> = self.terms.iter().skip(1).map(String::as_str).collect();
        let rhs = if rhs.is_empty() {
            "1".to_string()
        } else {
            rhs.join(" + ")
        };
        writeln!(
            f,
            "Formula: {} ~ {} + (1 | {})",
            self.response, rhs, self.group
        )?;
        writeln!(f, "Status: {}", status_text(self.status))?;
        if let Some(m) = &self.message {
            writeln!(f, "  {m}")?;
        }
        writeln!(f)?;
        if let (Some(aic), Some(bic), Some(ll), Some(dev)) =
            (self.aic, self.bic, self.log_lik, self.deviance)
        {
            writeln!(
                f,
                "{:>12} {:>12} {:>12} {:>12} {:>9}",
                "AIC", "BIC", "logLik", "deviance", "df.resid"
            )?;
            writeln!(
                f,
                "{aic:>12.4} {bic:>12.4} {ll:>12.4} {dev:>12.4} {:>9}",
                self.df_resid
            )?;
            writeln!(f)?;
        }
        if let Some(r) = &self.scaled_residuals {
            writeln!(f, "Scaled residuals:")?;
            write!(f, "{r}")?;
            writeln!(f)?;
        }
        if let (Some(v), Some(sd)) = (self.random_intercept_variance, self.random_intercept_sd) {
            let w = self.group.len().max(6);
            writeln!(f, "Random effects:")?;
            writeln!(
                f,
                " {:w$} {:11} {:>10} {:>10}",
                "Groups", "Name", "Variance", "Std.Dev."
            )?;
            writeln!(
                f,
                " {:w$} {:11} {v:>10.4} {sd:>10.4}",
                self.group, "(Intercept)"
            )?;
        }
        writeln!(
            f,
            "Number of obs: {}, groups:  {}, {}",
            self.n_obs, self.group, self.n_groups
        )?;
        if let Some(c) = &self.fixed_effects {
            writeln!(f)?;
            writeln!(f, "Fixed effects:")?;
            write!(f, "{}", coefficient_table(c))?;
        }
        writeln!(f)?;
        writeln!(f, "Newton iterations (outer problem): {}", self.iterations)
    }
}

/// Human-readable status.
pub fn status_text(s: GlmmStatus) -> &'static str {
    match s {
        GlmmStatus::Converged => "converged",
        GlmmStatus::Singular => "boundary (singular) fit",
        GlmmStatus::Separated => "separation: no finite maximum-likelihood estimate",
        GlmmStatus::NotConverged => "did not converge",
    }
}

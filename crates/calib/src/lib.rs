//! Calibration: refit riskmerge's risk models and gap distributions from data.
//!
//! The dissertation's coefficients were fitted in R (`glm`, `lme4::glmer`,
//! `fitdistrplus::fitdist`) on NGSIM and SUMO data; a deployment elsewhere must refit them on
//! its own data. This crate does the three fits itself:
//!
//! - [`logit`]: binary logistic regression by IRLS with the figures of R's
//!   `summary(glm(family = binomial))`; complete and quasi-complete separation are detected
//!   by linear programming and reported as a status, as is non-convergence. [`holdout`] adds
//!   the stratified train/test evaluation of the dissertation's Appendix D.
//! - [`glmm`]: logistic regression with a random intercept per group, maximum likelihood by
//!   the Laplace approximation (what `glmer` does with its default `nAGQ = 1`), with the
//!   figures of Appendix C.
//! - [`dist`]: maximum-likelihood fits of Weibull, lognormal, gamma, uniform and normal
//!   distributions with log-likelihood and AIC; [`gaps`] applies them to the four gap types
//!   of METHOD.md §3 and compares with the dissertation's Table 3.3.
//!
//! Input is a CSV [`table::Table`] read by column name; every error names the file, line and
//! column. Nothing here reads a clock or a global random source: the hold-out split takes
//! its seed as an argument.

#![warn(missing_docs)]

pub mod coef_table;
pub mod design;
pub mod dist;
pub mod error;
pub mod gaps;
pub mod glmm;
pub mod holdout;
pub mod logit;
pub mod special;
pub mod table;

pub use design::{Design, Grouping, INTERCEPT};
pub use error::{ModelError, TableError};
pub use table::Table;

/// Any error of this crate: bad table or a model the data cannot define.
#[derive(Debug, thiserror::Error)]
pub enum CalibError {
    /// Reading the table failed.
    #[error(transparent)]
    Table(#[from] TableError),
    /// The model cannot be built from the data.
    #[error(transparent)]
    Model(#[from] ModelError),
}

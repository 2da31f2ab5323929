//! Stratified hold-out evaluation of a binary classifier (dissertation Appendix D): split the
//! rows into training and test sets keeping each class's share, fit on the training rows,
//! classify the test rows at a probability threshold, report the confusion matrix and rates.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::design::Design;
use crate::error::ModelError;
use crate::logit::{IrlsOptions, LogitFit, fit_logit};

/// Training and test row indices (each sorted ascending).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Split {
    /// Rows to fit on.
    pub train: Vec<usize>,
    /// Rows to evaluate on.
    pub test: Vec<usize>,
}

/// Confusion matrix; positive = class 1 (risky).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Confusion {
    /// Actual 0, predicted 0.
    pub tn: usize,
    /// Actual 0, predicted 1.
    pub fp: usize,
    /// Actual 1, predicted 0 (serialised as `fn`).
    #[serde(rename = "fn")]
    pub fn_: usize,
    /// Actual 1, predicted 1.
    pub tp: usize,
}

/// Appendix D's performance measures; `None` where the denominator is zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// (TP + TN) / all.
    pub accuracy: Option<f64>,
    /// TP / (TP + FP).
    pub precision: Option<f64>,
    /// TP / (TP + FN).
    pub recall: Option<f64>,
    /// Harmonic mean of precision and recall.
    pub f1: Option<f64>,
    /// FN / (FN + TP).
    pub fn_rate: Option<f64>,
    /// FP / (FP + TN).
    pub fp_rate: Option<f64>,
}

/// Everything a hold-out evaluation produces.
#[derive(Debug, Clone, Serialize)]
pub struct Holdout {
    /// Share of each class put in the test set.
    pub test_fraction: f64,
    /// Seed of the shuffle.
    pub seed: u64,
    /// Classify as 1 when the predicted probability exceeds this.
    pub threshold: f64,
    /// Training rows.
    pub n_train: usize,
    /// Test rows.
    pub n_test: usize,
    /// Fit on the training rows.
    pub train_fit: LogitFit,
    /// Confusion matrix on the test rows (`None` if the training fit has no estimates).
    pub confusion: Option<Confusion>,
    /// Rates derived from it.
    pub metrics: Option<Metrics>,
}

/// Splits rows by class: within each class, a seeded shuffle puts `round(fraction · n_class)`
/// rows in the test set. Both sets keep at least one row of each class.
pub fn stratified_split(y: &[f64], fraction: f64, seed: u64) -> Result<Split, ModelError> {
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(ModelError::Holdout(format!(
            "the test fraction must be in (0, 1), got {fraction}"
        )));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut split = Split {
        train: Vec::new(),
        test: Vec::new(),
    };
    for class in [0.0, 1.0] {
        let mut rows: Vec<usize> = (0..y.len()).filter(|&i| y[i] == class).collect();
        if rows.len() < 2 {
            return Err(ModelError::Holdout(format!(
                "class {class} has {} row(s): at least 2 are needed to have it in both sets",
                rows.len()
            )));
        }
        rows.shuffle(&mut rng);
        let k = ((fraction * rows.len() as f64).round() as usize).clamp(1, rows.len() - 1);
        split.test.extend_from_slice(&rows[..k]);
        split.train.extend_from_slice(&rows[k..]);
    }
    split.train.sort_unstable();
    split.test.sort_unstable();
    Ok(split)
}

impl Confusion {
    /// Counts predictions `p > threshold` against the actual classes.
    pub fn count(actual: &[f64], prob: &[f64], threshold: f64) -> Confusion {
        let mut c = Confusion {
            tn: 0,
            fp: 0,
            fn_: 0,
            tp: 0,
        };
        for (&a, &p) in actual.iter().zip(prob) {
            match (a == 1.0, p > threshold) {
                (false, false) => c.tn += 1,
                (false, true) => c.fp += 1,
                (true, false) => c.fn_ += 1,
                (true, true) => c.tp += 1,
            }
        }
        c
    }

    /// Appendix D's rates.
    pub fn metrics(&self) -> Metrics {
        let r = |num: usize, den: usize| (den > 0).then(|| num as f64 / den as f64);
        let (tn, fp, fn_, tp) = (self.tn, self.fp, self.fn_, self.tp);
        let precision = r(tp, tp + fp);
        let recall = r(tp, tp + fn_);
        let f1 = match (precision, recall) {
            (Some(p), Some(q)) if p > 0.0 && q > 0.0 => Some(2.0 / (1.0 / p + 1.0 / q)),
            (Some(_), Some(_)) => Some(0.0),
            _ => None,
        };
        Metrics {
            accuracy: r(tp + tn, tn + fp + fn_ + tp),
            precision,
            recall,
            f1,
            fn_rate: r(fn_, fn_ + tp),
            fp_rate: r(fp, fp + tn),
        }
    }
}

/// Fits on a stratified training set and evaluates on the rest.
pub fn holdout(
    design: &Design,
    response: &str,
    fraction: f64,
    seed: u64,
    threshold: f64,
    opts: IrlsOptions,
) -> Result<Holdout, ModelError> {
    let y: Vec<f64> = design.y.iter().copied().collect();
    let split = stratified_split(&y, fraction, seed)?;
    let train = design.subset(&split.train);
    if train.n() < train.p() {
        return Err(ModelError::TooFew {
            n: train.n(),
            k: train.p(),
        });
    }
    let fit = fit_logit(&train, response, opts);
    let probs: Option<Vec<f64>> = split
        .test
        .iter()
        .map(|&i| fit.predict(&design.x.row(i).iter().copied().collect::<Vec<_>>()))
        .collect();
    let confusion = probs.map(|p| {
        let actual: Vec<f64> = split.test.iter().map(|&i| design.y[i]).collect();
        Confusion::count(&actual, &p, threshold)
    });
    Ok(Holdout {
        test_fraction: fraction,
        seed,
        threshold,
        n_train: split.train.len(),
        n_test: split.test.len(),
        train_fit: fit,
        metrics: confusion.map(|c| c.metrics()),
        confusion,
    })
}

impl std::fmt::Display for Holdout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "Stratified hold-out: {:.0} % of each class for testing (seed {}), {} training and {} test rows",
            100.0 * self.test_fraction,
            self.seed,
            self.n_train,
            self.n_test
        )?;
        writeln!(
            f,
            "Training fit: {}",
            crate::logit::status_text(self.train_fit.status)
        )?;
        let (Some(c), Some(m)) = (self.confusion, self.metrics) else {
            return writeln!(f, "No confusion matrix: the training fit has no estimates.");
        };
        writeln!(
            f,
            "Confusion matrix (positive = 1, predicted 1 when p > {}):",
            self.threshold
        )?;
        writeln!(f, "{:>18} {:>14} {:>14}", "", "Predicted 0", "Predicted 1")?;
        writeln!(
            f,
            "{:>18} {:>14} {:>14}",
            "Actual 0",
            format!("TN={}", c.tn),
            format!("FP={}", c.fp)
        )?;
        writeln!(
            f,
            "{:>18} {:>14} {:>14}",
            "Actual 1",
            format!("FN={}", c.fn_),
            format!("TP={}", c.tp)
        )?;
        let v = |x: Option<f64>| x.map_or_else(|| "undefined".to_string(), |x| format!("{x:.4}"));
        writeln!(f, "Accuracy  {}", v(m.accuracy))?;
        writeln!(f, "Precision {}", v(m.precision))?;
        writeln!(f, "Recall    {}", v(m.recall))?;
        writeln!(f, "F1 score  {}", v(m.f1))?;
        writeln!(f, "FN rate   {}", v(m.fn_rate))?;
        writeln!(f, "FP rate   {}", v(m.fp_rate))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn appendix_d_tables_d1_d2() {
        // Table D-1: TN=7 FP=8 FN=5 TP=65 → Table D-2 (two decimals).
        let m = Confusion {
            tn: 7,
            fp: 8,
            fn_: 5,
            tp: 65,
        }
        .metrics();
        let r2 = |v: Option<f64>| (v.unwrap() * 100.0).round() / 100.0;
        assert_eq!(
            [
                r2(m.accuracy),
                r2(m.precision),
                r2(m.recall),
                r2(m.f1),
                r2(m.fn_rate),
                r2(m.fp_rate)
            ],
            [0.85, 0.89, 0.93, 0.91, 0.07, 0.53]
        );
        // Table D-3 → D-4.
        let m = Confusion {
            tn: 2,
            fp: 43,
            fn_: 2,
            tp: 48,
        }
        .metrics();
        assert_eq!(
            [r2(m.accuracy), r2(m.precision), r2(m.recall), r2(m.f1)],
            [0.53, 0.53, 0.96, 0.68]
        );
        assert_eq!([r2(m.fn_rate), r2(m.fp_rate)], [0.04, 0.96]);
    }

    #[test]
    fn undefined_rates_are_none() {
        let m = Confusion {
            tn: 5,
            fp: 0,
            fn_: 0,
            tp: 0,
        }
        .metrics();
        assert_eq!(
            (m.precision, m.recall, m.f1, m.fp_rate),
            (None, None, None, Some(0.0))
        );
    }

    #[test]
    fn split_is_stratified_seeded_and_disjoint() {
        let y: Vec<f64> = (0..100)
            .map(|i| if i % 4 == 0 { 1.0 } else { 0.0 })
            .collect();
        let a = stratified_split(&y, 0.2, 7).unwrap();
        assert_eq!(a, stratified_split(&y, 0.2, 7).unwrap());
        assert_ne!(a, stratified_split(&y, 0.2, 8).unwrap());
        assert_eq!(a.test.len(), 20);
        assert_eq!(a.test.iter().filter(|&&i| y[i] == 1.0).count(), 5);
        let mut all: Vec<usize> = a.train.iter().chain(&a.test).copied().collect();
        all.sort_unstable();
        assert_eq!(all, (0..100).collect::<Vec<_>>());
        assert!(stratified_split(&y, 1.0, 1).is_err());
        assert!(stratified_split(&[0.0, 0.0, 1.0], 0.5, 1).is_err());
    }
}

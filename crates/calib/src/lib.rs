//! Calibration: logistic regression (IRLS), logistic GLMM (Laplace), gap-distribution maximum likelihood.

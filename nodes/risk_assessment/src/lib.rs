//! Crash-risk models: TTC, priors, gap likelihoods, posteriors (pure logic of the risk_assessment node).

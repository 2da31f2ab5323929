//! Range checks of a deserialized config; each violation names the full dotted key.

use std::fmt;

/// An interval of allowed values, each end open or closed (an infinite end is open).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Whether `lo` itself is allowed.
    pub lo_closed: bool,
    /// Whether `hi` itself is allowed.
    pub hi_closed: bool,
}

impl Range {
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_closed: true,
            hi_closed: true,
        }
    }
    /// `(lo, hi)`.
    pub const fn open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_closed: false,
            hi_closed: false,
        }
    }
    /// `(0, inf)`.
    pub const fn positive() -> Self {
        Self::open(0.0, f64::INFINITY)
    }
    /// `[0, inf)`.
    pub const fn non_negative() -> Self {
        Self {
            lo: 0.0,
            hi: f64::INFINITY,
            lo_closed: true,
            hi_closed: false,
        }
    }
    /// `(-inf, inf)`: any finite value.
    pub const fn finite() -> Self {
        Self::open(f64::NEG_INFINITY, f64::INFINITY)
    }
    /// `[0, 1]`: a probability.
    pub const fn unit() -> Self {
        Self::closed(0.0, 1.0)
    }
    /// Whether `x` lies in the range (NaN never does).
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.lo_closed {
            x >= self.lo
        } else {
            x > self.lo
        };
        let below = if self.hi_closed {
            x <= self.hi
        } else {
            x < self.hi
        };
        above && below
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let end = |x: f64| {
            if x.is_infinite() {
                if x > 0.0 { "inf".into() } else { "-inf".into() }
            } else {
                format!("{x}")
            }
        };
        write!(
            f,
            "{}{}, {}{}",
            if self.lo_closed { '[' } else { '(' },
            end(self.lo),
            end(self.hi),
            if self.hi_closed { ']' } else { ')' }
        )
    }
}

/// One failed check.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Full dotted key.
    pub key: String,
    /// The value found, as text.
    pub value: String,
    /// What is allowed (a range or a rule).
    pub allowed: String,
}

/// Collects violations while a config checks its fields; keys are joined under the
/// current group prefix.
#[derive(Debug, Default)]
pub struct Checker {
    prefix: Vec<String>,
    violations: Vec<Violation>,
}

impl Checker {
    /// A checker with no violations.
    pub fn new() -> Self {
        Self::default()
    }

    fn full(&self, key: &str) -> String {
        let mut parts = self.prefix.clone();
        parts.push(key.to_owned());
        parts.join(".")
    }

    /// Run `f` with keys under the group `name` (nested calls nest).
    pub fn group(&mut self, name: &str, f: impl FnOnce(&mut Self)) {
        self.prefix.push(name.to_owned());
        f(self);
        self.prefix.pop();
    }

    /// Require `value` to lie in `range`.
    pub fn range(&mut self, key: &str, value: f64, range: Range) {
        if !range.contains(value) {
            let key = self.full(key);
            self.violations.push(Violation {
                key,
                value: format!("{value}"),
                allowed: range.to_string(),
            });
        }
    }

    /// Record a violation when `ok` is false; `allowed` describes the rule.
    pub fn rule(&mut self, key: &str, value: impl fmt::Display, ok: bool, allowed: &str) {
        if !ok {
            let key = self.full(key);
            self.violations.push(Violation {
                key,
                value: value.to_string(),
                allowed: allowed.to_owned(),
            });
        }
    }

    /// The violations found, in check order.
    pub fn violations(&self) -> &[Violation] {
        &self.violations
    }

    /// Consume the checker, returning the violations.
    pub fn into_violations(self) -> Vec<Violation> {
        self.violations
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_display() {
        assert!(Range::positive().contains(1e-300));
        assert!(!Range::positive().contains(0.0));
        assert!(!Range::positive().contains(f64::INFINITY));
        assert!(Range::unit().contains(0.0) && Range::unit().contains(1.0));
        assert!(!Range::unit().contains(f64::NAN));
        assert_eq!(Range::positive().to_string(), "(0, inf)");
        assert_eq!(Range::unit().to_string(), "[0, 1]");
        assert_eq!(Range::non_negative().to_string(), "[0, inf)");
    }

    #[test]
    fn keys_nest_under_groups() {
        let mut c = Checker::new();
        c.group("a", |c| {
            c.group("b", |c| c.range("shape", -1.0, Range::positive()))
        });
        c.rule("order", "3 > 2", false, "min < max");
        c.range("ok", 0.5, Range::unit());
        assert_eq!(
            c.violations(),
            [
                Violation {
                    key: "a.b.shape".into(),
                    value: "-1".into(),
                    allowed: "(0, inf)".into()
                },
                Violation {
                    key: "order".into(),
                    value: "3 > 2".into(),
                    allowed: "min < max".into()
                },
            ]
        );
    }
}

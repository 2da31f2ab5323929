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

/// What a config's validation allows for one key, as noted by a recording [`Checker`]
/// (the generator turns these into the schema's `minimum`/`maximum` and the README's
/// range column, so a range is written only in `validate`).
#[derive(Debug, Clone, PartialEq)]
pub enum Allowed {
    /// [`Checker::range`]: an interval.
    Range(Range),
    /// [`Checker::rule`]: a rule in words.
    Rule(String),
}

/// One check a recording [`Checker`] saw, whether or not it passed.
#[derive(Debug, Clone, PartialEq)]
pub struct Noted {
    /// Full dotted key.
    pub key: String,
    /// What the check allows.
    pub allowed: Allowed,
}

/// Collects violations while a config checks its fields; keys are joined under the
/// current group prefix. A [`Checker::recording`] checker also notes every check it sees.
#[derive(Debug, Default)]
pub struct Checker {
    prefix: Vec<String>,
    violations: Vec<Violation>,
    notes: Option<Vec<Noted>>,
}

impl Checker {
    /// A checker with no violations.
    pub fn new() -> Self {
        Self::default()
    }

    /// A checker that also notes every check, passed or not ([`Checker::notes`]).
    pub fn recording() -> Self {
        Self {
            notes: Some(Vec::new()),
            ..Self::default()
        }
    }

    /// The checks noted by a [`Checker::recording`] checker, in check order (empty for a
    /// plain checker).
    pub fn notes(&self) -> &[Noted] {
        self.notes.as_deref().unwrap_or(&[])
    }

    fn note(&mut self, key: &str, allowed: Allowed) {
        let key = self.full(key);
        if let Some(n) = self.notes.as_mut() {
            n.push(Noted { key, allowed });
        }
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
        self.note(key, Allowed::Range(range));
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
        self.note(key, Allowed::Rule(allowed.to_owned()));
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
        assert!(c.notes().is_empty(), "a plain checker notes nothing");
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

    #[test]
    fn a_recording_checker_notes_passed_and_failed_checks() {
        let mut c = Checker::recording();
        c.group("g", |c| c.range("x", 0.5, Range::unit()));
        c.range("y", -1.0, Range::positive());
        c.rule("z", 1, true, "below w");
        assert_eq!(
            c.notes(),
            [
                Noted {
                    key: "g.x".into(),
                    allowed: Allowed::Range(Range::unit())
                },
                Noted {
                    key: "y".into(),
                    allowed: Allowed::Range(Range::positive())
                },
                Noted {
                    key: "z".into(),
                    allowed: Allowed::Rule("below w".into())
                },
            ]
        );
        assert_eq!(c.violations().len(), 1);
    }
}

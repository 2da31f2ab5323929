//! A flat set of parameters with dotted names, and the merge rules.

use std::collections::BTreeMap;

use crate::value::{Origin, ParamValue};

/// One parameter: its value and where the value came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The value.
    pub value: ParamValue,
    /// Where it was set.
    pub origin: Origin,
}

/// Parameters of one node by full dotted name (`merge.lead.intercept`), sorted by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamSet {
    params: BTreeMap<String, Param>,
}

impl ParamSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set (or replace) one parameter.
    pub fn insert(&mut self, name: impl Into<String>, value: ParamValue, origin: Origin) {
        self.params.insert(name.into(), Param { value, origin });
    }

    /// The parameter of that full name.
    pub fn get(&self, name: &str) -> Option<&Param> {
        self.params.get(name)
    }

    /// Where the parameter of that name was set, if it is set.
    pub fn origin(&self, name: &str) -> Option<&Origin> {
        self.params.get(name).map(|p| &p.origin)
    }

    /// Remove one parameter; returns it if it was set.
    pub fn remove(&mut self, name: &str) -> Option<Param> {
        self.params.remove(name)
    }

    /// Remove every parameter of the group `prefix` (`prefix` itself and `prefix.*`).
    pub fn remove_group(&mut self, prefix: &str) {
        let dotted = format!("{prefix}.");
        self.params
            .retain(|k, _| k != prefix && !k.starts_with(&dotted));
    }

    /// All parameters, sorted by name.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Param)> {
        self.params.iter().map(|(k, v)| (k.as_str(), v))
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// Apply a later source: each of its parameters replaces the one of the same name
    /// (rcl's rule; earlier parameters it does not mention are kept).
    pub fn merge(&mut self, later: ParamSet) {
        self.params.extend(later.params);
    }

    /// Like [`merge`](Self::merge), but a group whose tag key (`<group>.<tag>`, e.g.
    /// `likelihood.lead.risky.family`) is set by the later source is replaced as a whole:
    /// the earlier `<group>.*` parameters are dropped first, so switching a distribution's
    /// family does not leave the old family's parameters behind.
    pub fn merge_tagged(&mut self, later: ParamSet, tag: &str) {
        let suffix = format!(".{tag}");
        let groups: Vec<String> = later
            .params
            .keys()
            .filter_map(|k| k.strip_suffix(&suffix).map(str::to_owned))
            .collect();
        for g in groups {
            self.remove_group(&g);
        }
        self.merge(later);
    }
}

impl FromIterator<(String, Param)> for ParamSet {
    fn from_iter<I: IntoIterator<Item = (String, Param)>>(iter: I) -> Self {
        Self {
            params: iter.into_iter().collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(line: usize) -> Origin {
        Origin::File {
            file: "f.yaml".into(),
            line,
        }
    }

    #[test]
    fn later_wins_per_key() {
        let mut a = ParamSet::new();
        a.insert("x", ParamValue::Integer(1), at(1));
        a.insert("y", ParamValue::Integer(2), at(2));
        let mut b = ParamSet::new();
        b.insert(
            "y",
            ParamValue::Integer(3),
            Origin::CommandLine("y:=3".into()),
        );
        a.merge(b);
        assert_eq!(a.get("x").map(|p| &p.value), Some(&ParamValue::Integer(1)));
        assert_eq!(a.get("y").map(|p| &p.value), Some(&ParamValue::Integer(3)));
        assert_eq!(a.origin("y"), Some(&Origin::CommandLine("y:=3".into())));
    }

    #[test]
    fn tagged_group_is_replaced_whole() {
        let mut a = ParamSet::new();
        a.insert("d.family", ParamValue::String("weibull".into()), at(1));
        a.insert("d.scale", ParamValue::Double(2.0), at(2));
        a.insert("d.shape", ParamValue::Double(1.5), at(3));
        a.insert("dx.scale", ParamValue::Double(9.0), at(4));
        let mut b = ParamSet::new();
        b.insert("d.family", ParamValue::String("gamma".into()), at(10));
        b.insert("d.rate", ParamValue::Double(0.1), at(11));
        a.merge_tagged(b, "family");
        let names: Vec<&str> = a.iter().map(|(k, _)| k).collect();
        assert_eq!(names, ["d.family", "d.rate", "dx.scale"]);
    }

    #[test]
    fn untagged_merge_keeps_group() {
        let mut a = ParamSet::new();
        a.insert("d.scale", ParamValue::Double(2.0), at(2));
        let mut b = ParamSet::new();
        b.insert("d.shape", ParamValue::Double(1.0), at(3));
        a.merge_tagged(b, "family");
        assert_eq!(a.len(), 2);
    }
}

//! Where a node that follows the whole graph (the recorder, the live view) runs: its
//! namespace and its clock topic as remapped, and which topics lie in that namespace.

/// A node's namespace and its resolved `/clock`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Scope {
    /// The node's namespace (`/` or `/av1`).
    pub namespace: String,
    /// The resolved `/clock` (`/clock`, or `/av1/clock` when remapped).
    pub clock_topic: String,
}

impl Scope {
    /// The root namespace, `/clock`.
    pub fn root() -> Self {
        Scope {
            namespace: "/".to_owned(),
            clock_topic: "/clock".to_owned(),
        }
    }

    /// Whether `topic` lies in this namespace (every topic does in the root namespace).
    pub fn contains(&self, topic: &str) -> bool {
        self.namespace == "/"
            || topic
                .strip_prefix(self.namespace.as_str())
                .is_some_and(|rest| rest.starts_with('/'))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topics_of_a_namespace() {
        let av1 = Scope {
            namespace: "/av1".into(),
            clock_topic: "/av1/clock".into(),
        };
        assert!(av1.contains("/av1/risk/merge"));
        assert!(!av1.contains("/av10/risk/merge"));
        assert!(!av1.contains("/risk/merge"));
        assert!(Scope::root().contains("/av1/risk/merge"));
    }
}

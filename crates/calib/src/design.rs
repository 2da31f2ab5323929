//! The design of a binary regression: response, model matrix with intercept, optional groups.

use nalgebra::{DMatrix, DVector};

use crate::error::{ModelError, TableError};
use crate::table::Table;

/// Name of the intercept term, as R prints it.
pub const INTERCEPT: &str = "(Intercept)";

/// A binary response and its model matrix (first column the intercept).
#[derive(Debug, Clone)]
pub struct Design {
    /// Term names, `(Intercept)` first.
    pub terms: Vec<String>,
    /// `n × p` model matrix.
    pub x: DMatrix<f64>,
    /// Response, each 0 or 1.
    pub y: DVector<f64>,
}

/// Group membership of each observation, for a random intercept.
#[derive(Debug, Clone)]
pub struct Grouping {
    /// Grouping column.
    pub column: String,
    /// Group labels in order of first appearance.
    pub labels: Vec<String>,
    /// For each group, the rows that belong to it.
    pub members: Vec<Vec<usize>>,
}

impl Design {
    /// Builds a design from columns. `columns[k]` holds term `terms[k]`; an intercept is added.
    /// Fails if the response has one class, a term repeats or is aliased, or `n < p`.
    pub fn new(
        response: &str,
        terms: &[String],
        columns: &[Vec<f64>],
        y: Vec<f64>,
    ) -> Result<Design, ModelError> {
        let n = y.len();
        let p = terms.len() + 1;
        for (k, t) in terms.iter().enumerate() {
            if terms[..k].contains(t) || t == INTERCEPT {
                return Err(ModelError::DuplicateTerm { term: t.clone() });
            }
        }
        if columns.len() != terms.len() || columns.iter().any(|c| c.len() != n) {
            return Err(ModelError::Invalid(
                "every term needs one value per observation".into(),
            ));
        }
        if n < p {
            return Err(ModelError::TooFew { n, k: p });
        }
        let ones = y.iter().filter(|&&v| v == 1.0).count();
        if ones == 0 || ones == n {
            return Err(ModelError::OneClass {
                response: response.to_string(),
                value: u8::from(ones == n),
            });
        }
        let x = DMatrix::from_fn(n, p, |i, j| if j == 0 { 1.0 } else { columns[j - 1][i] });
        let mut names = vec![INTERCEPT.to_string()];
        names.extend(terms.iter().cloned());
        if let Some(j) = first_aliased(&x) {
            return Err(ModelError::Aliased {
                term: names[j].clone(),
            });
        }
        Ok(Design {
            terms: names,
            x,
            y: DVector::from_vec(y),
        })
    }

    /// Reads `response` and `terms` from a table.
    pub fn from_table(
        table: &Table,
        response: &str,
        terms: &[String],
    ) -> Result<Design, crate::CalibError> {
        let y = table.binary(response)?;
        let cols = terms
            .iter()
            .map(|t| table.numeric(t))
            .collect::<Result<Vec<_>, TableError>>()?;
        Ok(Design::new(response, terms, &cols, y)?)
    }

    /// Number of observations.
    pub fn n(&self) -> usize {
        self.y.len()
    }

    /// Number of coefficients (with the intercept).
    pub fn p(&self) -> usize {
        self.x.ncols()
    }

    /// The design restricted to `rows` (in that order).
    pub fn subset(&self, rows: &[usize]) -> Design {
        let x = DMatrix::from_fn(rows.len(), self.p(), |i, j| self.x[(rows[i], j)]);
        let y = DVector::from_fn(rows.len(), |i, _| self.y[rows[i]]);
        Design {
            terms: self.terms.clone(),
            x,
            y,
        }
    }
}

impl Grouping {
    /// Groups rows by label, in order of first appearance.
    pub fn new(column: &str, labels: &[String]) -> Grouping {
        let mut names: Vec<String> = Vec::new();
        let mut members: Vec<Vec<usize>> = Vec::new();
        let mut index = std::collections::HashMap::new();
        for (i, l) in labels.iter().enumerate() {
            let g = *index.entry(l.clone()).or_insert_with(|| {
                names.push(l.clone());
                members.push(Vec::new());
                names.len() - 1
            });
            members[g].push(i);
        }
        Grouping {
            column: column.to_string(),
            labels: names,
            members,
        }
    }

    /// Number of groups.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// True if there are no groups.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }
}

/// The first column that is, relative to its own size, numerically a linear combination of the
/// columns before it (modified Gram–Schmidt, relative tolerance 1e-9), as R's pivoting QR would
/// alias it.
fn first_aliased(x: &DMatrix<f64>) -> Option<usize> {
    let mut basis: Vec<DVector<f64>> = Vec::new();
    for j in 0..x.ncols() {
        let mut v = x.column(j).into_owned();
        let norm0 = v.norm();
        for q in &basis {
            let c = q.dot(&v);
            v -= q * c;
        }
        let norm = v.norm();
        if norm0 == 0.0 || norm <= 1e-9 * norm0 {
            return Some(j);
        }
        basis.push(v / norm);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aliased_duplicate_and_one_class_are_rejected() {
        let t = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let y = vec![0.0, 1.0, 0.0, 1.0];
        let a = vec![1.0, 2.0, 3.0, 5.0];
        let b: Vec<f64> = a.iter().map(|v| 2.0 * v + 1.0).collect();
        let e = Design::new("y", &t(&["a", "b"]), &[a.clone(), b], y.clone()).unwrap_err();
        assert_eq!(e, ModelError::Aliased { term: "b".into() });
        let e = Design::new("y", &t(&["c"]), &[vec![3.0; 4]], y.clone()).unwrap_err();
        assert_eq!(e, ModelError::Aliased { term: "c".into() });
        let e = Design::new("y", &t(&["a", "a"]), &[a.clone(), a.clone()], y).unwrap_err();
        assert_eq!(e, ModelError::DuplicateTerm { term: "a".into() });
        let e = Design::new("y", &t(&["a"]), &[a], vec![1.0; 4]).unwrap_err();
        assert_eq!(
            e,
            ModelError::OneClass {
                response: "y".into(),
                value: 1
            }
        );
    }

    #[test]
    fn groups_keep_first_appearance_order() {
        let l: Vec<String> = ["b", "a", "b", "c"].iter().map(|s| s.to_string()).collect();
        let g = Grouping::new("id", &l);
        assert_eq!(g.labels, vec!["b", "a", "c"]);
        assert_eq!(g.members, vec![vec![0, 2], vec![1], vec![3]]);
    }
}

//! A set of parsed messages from one or more interface packages, with references resolved.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

use crate::ast::{BaseType, MessageSpec, TypeRef};
use crate::error::{LoadError, ParseError};
use crate::parser::parse_message;

/// Parsed messages keyed by type; every nested reference is checked by [`MessageSet::resolve`].
#[derive(Debug, Clone, Default)]
pub struct MessageSet {
    specs: BTreeMap<TypeRef, MessageSpec>,
}

impl MessageSet {
    /// An empty set.
    pub fn new() -> Self {
        MessageSet::default()
    }

    /// Adds one parsed message; a second definition of the same type is an error.
    pub fn add(&mut self, spec: MessageSpec) -> Result<(), LoadError> {
        if let Some(first) = self.specs.get(&spec.type_ref) {
            return Err(LoadError::Duplicate {
                name: spec.type_ref.full_name(),
                first: first.path.clone(),
                second: spec.path,
            });
        }
        self.specs.insert(spec.type_ref.clone(), spec);
        Ok(())
    }

    /// Parses and adds `text` as `package/msg/name` (`path` names it in errors).
    pub fn add_text(
        &mut self,
        package: &str,
        name: &str,
        text: &str,
        path: &Path,
    ) -> Result<(), LoadError> {
        self.add(parse_message(package, name, text, path)?)
    }

    /// Loads every `*.msg` file of `msg_dir` as messages of `package`; returns the files read
    /// (sorted, for build-script `rerun-if-changed` lines).
    pub fn load_package(
        &mut self,
        package: &str,
        msg_dir: &Path,
    ) -> Result<Vec<PathBuf>, LoadError> {
        let io = |source| LoadError::Io {
            path: msg_dir.to_path_buf(),
            source,
        };
        let mut files = Vec::new();
        for entry in fs::read_dir(msg_dir).map_err(io)? {
            let path = entry.map_err(io)?.path();
            if path.extension().is_some_and(|e| e == "msg") {
                files.push(path);
            }
        }
        files.sort();
        for path in &files {
            let text = fs::read_to_string(path).map_err(|source| LoadError::Io {
                path: path.clone(),
                source,
            })?;
            let name = path
                .file_stem()
                .and_then(|s| s.to_str())
                .ok_or_else(|| ParseError::new(path, 0, "file name is not valid UTF-8"))?;
            self.add_text(package, name, &text, path)?;
        }
        Ok(files)
    }

    /// Loads `root/<package>/msg/*.msg` for every package directory under `root`.
    pub fn load_tree(&mut self, root: &Path) -> Result<Vec<PathBuf>, LoadError> {
        let io = |source| LoadError::Io {
            path: root.to_path_buf(),
            source,
        };
        let mut packages = Vec::new();
        for entry in fs::read_dir(root).map_err(io)? {
            let path = entry.map_err(io)?.path();
            if path.join("msg").is_dir() {
                packages.push(path);
            }
        }
        packages.sort();
        let mut files = Vec::new();
        for dir in packages {
            let package = dir
                .file_name()
                .and_then(|s| s.to_str())
                .ok_or_else(|| ParseError::new(&dir, 0, "package directory name is not UTF-8"))?
                .to_string();
            files.extend(self.load_package(&package, &dir.join("msg"))?);
        }
        Ok(files)
    }

    /// Checks that every nested type exists and that no type contains itself.
    pub fn resolve(&self) -> Result<(), LoadError> {
        for spec in self.specs.values() {
            for field in &spec.fields {
                if let BaseType::Nested { target, .. } = &field.ty.base
                    && !self.specs.contains_key(target)
                {
                    return Err(ParseError::new(
                        &spec.path,
                        field.line,
                        format!("field `{}`: unknown type {target}", field.name),
                    )
                    .into());
                }
            }
        }
        for start in self.specs.keys() {
            let mut path = vec![start.clone()];
            self.check_acyclic(start, &mut path)?;
        }
        Ok(())
    }

    fn check_acyclic(&self, ty: &TypeRef, path: &mut Vec<TypeRef>) -> Result<(), LoadError> {
        for dep in self.direct_dependencies(ty) {
            if path.contains(&dep) {
                path.push(dep);
                let chain: Vec<String> = path.iter().map(TypeRef::full_name).collect();
                return Err(LoadError::Cycle(chain.join(" -> ")));
            }
            path.push(dep.clone());
            self.check_acyclic(&dep, path)?;
            path.pop();
        }
        Ok(())
    }

    /// The message defining `ty`, if loaded.
    pub fn get(&self, ty: &TypeRef) -> Option<&MessageSpec> {
        self.specs.get(ty)
    }

    /// All messages, sorted by package then name.
    pub fn iter(&self) -> impl Iterator<Item = &MessageSpec> {
        self.specs.values()
    }

    /// Number of messages.
    pub fn len(&self) -> usize {
        self.specs.len()
    }

    /// True if no message was loaded.
    pub fn is_empty(&self) -> bool {
        self.specs.is_empty()
    }

    /// The distinct package names, sorted.
    pub fn packages(&self) -> BTreeSet<String> {
        self.specs.keys().map(|t| t.package.clone()).collect()
    }

    /// Types used directly by the fields of `ty` (sorted).
    pub fn direct_dependencies(&self, ty: &TypeRef) -> BTreeSet<TypeRef> {
        self.specs
            .get(ty)
            .map(|spec| {
                spec.fields
                    .iter()
                    .filter_map(|f| match &f.ty.base {
                        BaseType::Nested { target, .. } => Some(target.clone()),
                        BaseType::Primitive(_) => None,
                    })
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Every type `ty` depends on, directly or not (sorted, without `ty`).
    pub fn all_dependencies(&self, ty: &TypeRef) -> BTreeSet<TypeRef> {
        let mut out = BTreeSet::new();
        let mut stack: Vec<TypeRef> = self.direct_dependencies(ty).into_iter().collect();
        while let Some(dep) = stack.pop() {
            if out.insert(dep.clone()) {
                stack.extend(self.direct_dependencies(&dep));
            }
        }
        out.remove(ty);
        out
    }
}

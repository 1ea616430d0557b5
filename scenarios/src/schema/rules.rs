//! Small validation helpers shared by the section types: each failure becomes a
//! [`ScenarioError::Invalid`] naming the file and the field.

use std::path::Path;

use crate::error::{Result, ScenarioError};

/// The validation context: the file being validated, for error messages.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rules<'a> {
    path: &'a Path,
}

/// How far (m) from the world origin a position in a scenario may be: a work cell is metres
/// across; beyond this, products of coordinates lose their meaning.
pub(super) const MAX_COORDINATE_M: f64 = 1.0e4;

impl<'a> Rules<'a> {
    /// Rules reporting errors against `path`.
    pub(crate) fn new(path: &'a Path) -> Self {
        Self { path }
    }

    /// An [`ScenarioError::Invalid`] for `field`.
    pub(crate) fn fail(
        &self,
        field: impl Into<String>,
        reason: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            path: self.path.to_path_buf(),
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// `ok` or an error for `field`.
    pub(crate) fn ensure(
        &self,
        ok: bool,
        field: &str,
        reason: impl FnOnce() -> String,
    ) -> Result<()> {
        if ok {
            Ok(())
        } else {
            Err(self.fail(field, reason()))
        }
    }

    /// `v` is finite.
    pub(crate) fn finite(&self, field: &str, v: f64) -> Result<()> {
        self.ensure(v.is_finite(), field, || {
            format!("must be a finite number, got {v:?}")
        })
    }

    /// `v` is finite and > 0.
    pub(crate) fn positive(&self, field: &str, v: f64) -> Result<()> {
        self.ensure(v.is_finite() && v > 0.0, field, || {
            format!("must be finite and > 0, got {v:?}")
        })
    }

    /// `v` is finite and >= 0.
    pub(crate) fn non_negative(&self, field: &str, v: f64) -> Result<()> {
        self.ensure(v.is_finite() && v >= 0.0, field, || {
            format!("must be finite and >= 0, got {v:?}")
        })
    }

    /// Every entry of `vs` is finite; the reason names the first bad index.
    pub(crate) fn all_finite(&self, field: &str, vs: &[f64]) -> Result<()> {
        match vs.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(self.fail(field, format!("entry {i} must be finite, got {:?}", vs[i]))),
        }
    }

    /// Every entry of `vs` is a coordinate in metres within [`MAX_COORDINATE_M`] of the
    /// origin (finite, and small enough that products of coordinates cannot overflow).
    pub(crate) fn coordinates(&self, field: &str, vs: &[f64]) -> Result<()> {
        self.all_finite(field, vs)?;
        match vs.iter().position(|v| v.abs() > MAX_COORDINATE_M) {
            None => Ok(()),
            Some(i) => Err(self.fail(
                field,
                format!(
                    "entry {i} = {:e} m is more than {} km from the origin",
                    vs[i],
                    MAX_COORDINATE_M / 1000.0
                ),
            )),
        }
    }

    /// Every entry of `vs` is finite and > 0; the reason names the first bad index.
    pub(crate) fn all_positive(&self, field: &str, vs: &[f64]) -> Result<()> {
        match vs.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            None => Ok(()),
            Some(i) => Err(self.fail(
                field,
                format!("entry {i} must be finite and > 0, got {:?}", vs[i]),
            )),
        }
    }

    /// `s` is not empty (after trimming whitespace).
    pub(crate) fn non_empty(&self, field: &str, s: &str) -> Result<()> {
        self.ensure(!s.trim().is_empty(), field, || {
            "must not be empty".to_string()
        })
    }

    /// No name appears twice in `names`; `field_of(i)` names the i-th entry's field.
    pub(crate) fn unique<'n>(
        &self,
        names: impl IntoIterator<Item = (usize, &'n str)>,
        field_of: impl Fn(usize) -> String,
    ) -> Result<()> {
        let mut seen: Vec<(&str, usize)> = Vec::new();
        for (i, name) in names {
            if let Some((_, first)) = seen.iter().find(|(n, _)| *n == name) {
                return Err(self.fail(
                    field_of(i),
                    format!("name \"{name}\" is already used by entry {first}"),
                ));
            }
            seen.push((name, i));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_name_values_and_indices() {
        let r = Rules::new(Path::new("x.toml"));
        assert!(r.positive("a", 1.0).is_ok());
        assert!(r.positive("a", 0.0).is_err());
        assert!(r.positive("a", f64::NAN).is_err());
        assert!(r.non_negative("a", 0.0).is_ok());
        assert!(r.non_negative("a", f64::INFINITY).is_err());
        let e = r.all_finite("v", &[0.0, f64::NAN]).unwrap_err().to_string();
        assert!(e.contains("x.toml: v: entry 1"), "{e}");
        let e = r.unique([(0, "a"), (1, "b"), (2, "a")], |i| {
            format!("camera[{i}].name")
        });
        let e = e.unwrap_err().to_string();
        assert!(e.contains("camera[2].name") && e.contains("entry 0"), "{e}");
    }
}

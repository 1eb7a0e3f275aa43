//! Typed access to one TOML table, with every failure an [`LoadError::Invalid`] that names the
//! file, the table and the key.
//
// Numbers: an integer is accepted where a float is expected (it is converted to `f32`); a
// float is never accepted where an integer is expected. NaN and infinities (TOML's `nan` and
// `inf` literals) are rejected, and so is a finite value beyond the range of `f32`.

use std::path::Path;

use glam::Vec3;
use toml::{Table, Value};

use crate::LoadError;

/// One TOML table of a scene file, with the names used in error messages.
pub(crate) struct Tbl<'a> {
    /// The scene file.
    pub(crate) path: &'a Path,
    /// The table's name in messages: `camera`, `material.white`, `object "floor"`, …
    pub(crate) name: String,
    /// The table.
    pub(crate) table: &'a Table,
}

/// The name of a TOML value's type, with the value for scalars (for messages).
pub(crate) fn describe(v: &Value) -> String {
    match v {
        Value::String(s) => format!("the string {s:?}"),
        Value::Integer(i) => format!("the integer {i}"),
        Value::Float(f) => format!("the float {f:?}"),
        Value::Boolean(b) => format!("the boolean {b}"),
        Value::Datetime(d) => format!("the datetime {d}"),
        Value::Array(a) => format!("an array of {} element(s)", a.len()),
        Value::Table(_) => "a table".into(),
    }
}

impl<'a> Tbl<'a> {
    /// The table `table` named `name` in file `path`.
    pub(crate) fn new(path: &'a Path, name: impl Into<String>, table: &'a Table) -> Self {
        Self {
            path,
            name: name.into(),
            table,
        }
    }

    /// An [`LoadError::Invalid`] for `key` of this table.
    pub(crate) fn err(&self, key: &str, message: impl Into<String>) -> LoadError {
        LoadError::Invalid {
            path: self.path.to_path_buf(),
            table: self.name.clone(),
            key: key.into(),
            message: message.into(),
        }
    }

    /// Rejects any key not in `allowed`.
    pub(crate) fn check_keys(&self, allowed: &[&str]) -> Result<(), LoadError> {
        match self.table.keys().find(|k| !allowed.contains(&k.as_str())) {
            Some(k) => Err(self.err(
                k,
                format!("unknown key (expected one of: {})", allowed.join(", ")),
            )),
            None => Ok(()),
        }
    }

    /// The value of `key`, if present.
    pub(crate) fn get(&self, key: &str) -> Option<&'a Value> {
        self.table.get(key)
    }

    /// `value` (present) or the error "missing required key".
    pub(crate) fn required<T>(&self, key: &str, value: Option<T>) -> Result<T, LoadError> {
        value.ok_or_else(|| self.err(key, "missing required key"))
    }

    /// A number as `f32`: integer or float, finite and within the range of `f32`. `what`
    /// names the element in messages (the key, or `key[1]`).
    pub(crate) fn number_of(&self, key: &str, what: &str, v: &Value) -> Result<f32, LoadError> {
        // The element's name only when it says more than the key.
        let what = if what == key {
            String::new()
        } else {
            format!("{what}: ")
        };
        let x = match v {
            Value::Integer(i) => *i as f64,
            Value::Float(f) => *f,
            other => {
                return Err(self.err(
                    key,
                    format!("{what}expected a number, found {}", describe(other)),
                ));
            }
        };
        if !x.is_finite() {
            return Err(self.err(key, format!("{what}{x} is not a finite number")));
        }
        let y = x as f32;
        if !y.is_finite() {
            return Err(self.err(key, format!("{what}{x:e} is beyond the range of f32")));
        }
        Ok(y)
    }

    /// The number `key`, if present.
    pub(crate) fn number(&self, key: &str) -> Result<Option<f32>, LoadError> {
        self.get(key)
            .map(|v| self.number_of(key, key, v))
            .transpose()
    }

    /// The array `key` of exactly `n` elements, if present.
    pub(crate) fn array(&self, key: &str, n: usize) -> Result<Option<&'a [Value]>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Array(a)) if a.len() == n => Ok(Some(a.as_slice())),
            Some(Value::Array(a)) => Err(self.err(
                key,
                format!("expected an array of {n} elements, found {}", a.len()),
            )),
            Some(other) => Err(self.err(
                key,
                format!(
                    "expected an array of {n} elements, found {}",
                    describe(other)
                ),
            )),
        }
    }

    /// The three-number array `key`, if present.
    pub(crate) fn vec3(&self, key: &str) -> Result<Option<Vec3>, LoadError> {
        let Some(a) = self.array(key, 3)? else {
            return Ok(None);
        };
        let mut v = [0.0; 3];
        for (i, (x, e)) in v.iter_mut().zip(a).enumerate() {
            *x = self.number_of(key, &format!("{key}[{i}]"), e)?;
        }
        Ok(Some(Vec3::from_array(v)))
    }

    /// The colour `key`, if present, each channel in `[0, hi]` (or `[0, hi)` when `open`).
    pub(crate) fn rgb(&self, key: &str, hi: f32, open: bool) -> Result<Option<Vec3>, LoadError> {
        let Some(v) = self.vec3(key)? else {
            return Ok(None);
        };
        for (c, x) in ["red", "green", "blue"].iter().zip(v.to_array()) {
            self.check_range(key, &format!("{c} channel"), x, 0.0, hi, open)?;
        }
        Ok(Some(v))
    }

    /// Checks `lo ≤ x ≤ hi` (or `x < hi` when `open`); `what` names the value.
    pub(crate) fn check_range(
        &self,
        key: &str,
        what: &str,
        x: f32,
        lo: f32,
        hi: f32,
        open: bool,
    ) -> Result<(), LoadError> {
        let above = if open { x >= hi } else { x > hi };
        if x < lo || above {
            let close = if open || hi.is_infinite() { ")" } else { "]" };
            let hi = if hi.is_infinite() {
                "∞".to_string()
            } else {
                hi.to_string()
            };
            return Err(self.err(key, format!("{what} = {x} is outside [{lo}, {hi}{close}")));
        }
        Ok(())
    }

    /// The string `key`, if present.
    pub(crate) fn string(&self, key: &str) -> Result<Option<&'a str>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(other) => {
                Err(self.err(key, format!("expected a string, found {}", describe(other))))
            }
        }
    }

    /// The table `key`, if present.
    pub(crate) fn table(&self, key: &str) -> Result<Option<&'a Table>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(t)),
            Some(other) => {
                Err(self.err(key, format!("expected a table, found {}", describe(other))))
            }
        }
    }
}

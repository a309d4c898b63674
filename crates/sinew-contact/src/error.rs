//! Typed errors of the contact crate.

use thiserror::Error;

/// Everything that can go wrong when building contact geometry, validating
/// contact parameters or solving for a dissipation coefficient.
///
/// Validation errors name the object (`context`), the field, what was expected
/// and what was found, e.g. `environment object "table": field
/// contact.stiffness: expected a finite number > 0, found -5`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContactError {
    /// A field of a shape, parameter set, pose or scenario entry is out of range.
    #[error("{context}: field {field}: expected {expected}, found {found}")]
    Invalid {
        /// Which object the field belongs to (e.g. `environment object "table"`).
        context: String,
        /// Field path (e.g. `shape.radius`, `contact.restitution`).
        field: String,
        /// What the field must satisfy.
        expected: String,
        /// The offending value, formatted.
        found: String,
    },
    /// parry has no contact query for this pair of shapes (should not happen
    /// for the shapes this crate builds; reported rather than panicking).
    #[error("no contact query for body shape {shape} ({shape_kind}) against environment object {object} ({object_kind})")]
    Unsupported {
        /// Index of the body shape.
        shape: usize,
        /// Kind of the body shape.
        shape_kind: &'static str,
        /// Index of the environment object.
        object: usize,
        /// Kind of the environment object's shape.
        object_kind: &'static str,
    },
    /// The restitution → dissipation solve found no bracketing dissipation.
    #[error("dissipation_for_restitution: no dissipation c·v ≤ {max_cv} gives restitution {restitution} (exponent {exponent}); reachable minimum {reached}")]
    NoDissipation {
        /// Requested restitution.
        restitution: f64,
        /// Exponent n.
        exponent: f64,
        /// Largest dimensionless dissipation c·v tried.
        max_cv: f64,
        /// Restitution at `max_cv`.
        reached: f64,
    },
}

impl ContactError {
    /// Shorthand for [`ContactError::Invalid`].
    pub fn invalid(
        context: impl Into<String>,
        field: impl Into<String>,
        expected: impl Into<String>,
        found: impl std::fmt::Display,
    ) -> Self {
        ContactError::Invalid {
            context: context.into(),
            field: field.into(),
            expected: expected.into(),
            found: found.to_string(),
        }
    }
}

/// `Ok(())` if `x` is finite and `> 0`.
pub(crate) fn positive(ctx: &str, field: &str, x: f64) -> Result<(), ContactError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(ContactError::invalid(ctx, field, "a finite number > 0", x))
    }
}

/// `Ok(())` if `x` is finite and `>= 0`.
pub(crate) fn non_negative(ctx: &str, field: &str, x: f64) -> Result<(), ContactError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(ContactError::invalid(ctx, field, "a finite number >= 0", x))
    }
}

/// `Ok(())` if `x` is finite.
pub(crate) fn finite(ctx: &str, field: &str, x: f64) -> Result<(), ContactError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ContactError::invalid(ctx, field, "a finite number", x))
    }
}

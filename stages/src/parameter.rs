//! What a bad parameter is, for every parameter set of the libraries: [`InvalidParameter`], the
//! field (an enum of the set's fields, so that a caller maps it to where the value came from
//! without reading the message) and what was expected.

use std::fmt;

/// A parameter out of its range: `field` names it among its set's fields, `reason` says what was
/// expected and what was given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct InvalidParameter<F: fmt::Display + fmt::Debug> {
    /// Which field.
    pub field: F,
    /// What is wrong and what was expected.
    pub reason: String,
}

impl<F: fmt::Display + fmt::Debug> InvalidParameter<F> {
    /// `field` is wrong for `reason`.
    pub fn new(field: F, reason: impl Into<String>) -> Self {
        Self {
            field,
            reason: reason.into(),
        }
    }
}

/// `Ok` when `value` is finite and greater than zero, else the error of `field`.
pub fn positive<F: fmt::Display + fmt::Debug>(
    field: F,
    value: f64,
) -> Result<(), InvalidParameter<F>> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(InvalidParameter::new(
            field,
            format!("expected a finite number greater than zero, got {value}"),
        ))
    }
}

/// `Ok` when `value` is finite and zero or more, else the error of `field`.
pub fn non_negative<F: fmt::Display + fmt::Debug>(
    field: F,
    value: f64,
) -> Result<(), InvalidParameter<F>> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(InvalidParameter::new(
            field,
            format!("expected a finite number of zero or more, got {value}"),
        ))
    }
}

//! How an FMI call fails: a status other than fmi2OK and the message the
//! logger gets.

use super::types::{Status, DISCARD, ERROR};

/// A failed call: its status (Discard, Error or Fatal) and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    /// An Error with `message`.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: ERROR,
            message: message.into(),
        }
    }

    /// A Discard with `message`.
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: DISCARD,
            message: message.into(),
        }
    }
}

/// The result of an instance operation.
pub type Outcome<T = ()> = Result<T, Failure>;

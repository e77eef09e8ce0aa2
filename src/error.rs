//! Errors the core reports instead of panicking.
use std::fmt;

/// Everything that can go wrong in the core, with enough detail to act on.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A scene or parameter field is out of range or malformed.
    Invalid { field: String, message: String },
    /// A state became non-finite or exploded; the last good state is kept by the caller.
    BlowUp { step: u64, message: String },
    /// A resistance matrix is not positive definite; names the closest pair.
    NotPositiveDefinite { closest: (usize, usize), distance: f64 },
    /// The iterative solve stopped short of its tolerance (docs/MODEL.md §Iterative solve).
    NotConverged { iterations: usize, residual: f64, tolerance: f64 },
}

impl Error {
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid { field: field.into(), message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Invalid { field, message } => write!(f, "{field}: {message}"),
            Error::BlowUp { step, message } => write!(f, "blow-up at step {step}: {message}"),
            Error::NotPositiveDefinite { closest, distance } => write!(
                f,
                "resistance matrix is not positive definite (closest pair {} and {} at distance {distance:.6})",
                closest.0, closest.1
            ),
            Error::NotConverged { iterations, residual, tolerance } => write!(
                f,
                "the iterative solve did not converge: relative residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e}); use the direct solver or a looser fidelity.solver_tolerance"
            ),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// A JSON parse error (`serde_path_to_error`) as [`Error::Invalid`] naming the field it reached
/// (`fidelity.stepper`, `particles[1][1]`; an unknown field as written), or `whole` (`scene`,
/// `case`) for the text as a whole: malformed JSON, which no field path locates (a half-read key
/// would be named; the message gives the line and column), or no object at all.
pub(crate) fn json_error(whole: &str, e: serde_path_to_error::Error<serde_json::Error>) -> Error {
    use serde_path_to_error::Segment;
    let mut field = String::new();
    // A number too large for an f64 (1e999) is a syntax error of serde_json's, but its field is
    // known: the key before it was read whole.
    let located = e.inner().classify() == serde_json::error::Category::Data
        || e.inner().to_string().starts_with("number out of range");
    if located {
        for segment in e.path().iter() {
            match segment {
                Segment::Seq { index } if !field.is_empty() => field += &format!("[{index}]"),
                Segment::Map { key } | Segment::Enum { variant: key } => {
                    if !field.is_empty() {
                        field.push('.');
                    }
                    field += key;
                }
                _ => break,
            }
        }
    }
    if field.is_empty() {
        field = whole.to_string();
    }
    Error::invalid(field, e.into_inner().to_string())
}

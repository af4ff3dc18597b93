//! The `RacinglineError` hierarchy and the conversion from the core's error.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    _core,
    RacinglineError,
    PyException,
    "Base class of racingline's errors."
);
create_exception!(
    _core,
    InvalidInputError,
    RacinglineError,
    "Invalid parameter or input file."
);
create_exception!(
    _core,
    InfeasibleError,
    RacinglineError,
    "The problem has no feasible solution."
);

/// Wrapper so `?` converts core errors into Python exceptions.
pub struct CoreError(pub racingline::Error);

impl From<racingline::Error> for CoreError {
    fn from(e: racingline::Error) -> Self {
        CoreError(e)
    }
}

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        match e.0 {
            racingline::Error::Infeasible(_) | racingline::Error::BetweenVias { .. } => {
                InfeasibleError::new_err(e.0.to_string())
            }
            racingline::Error::Unverified(_) => RacinglineError::new_err(e.0.to_string()),
            // The field the core names travels as a structured attribute (`err.field`), so that callers
            // can say it in their own terms without parsing the message.
            racingline::Error::InvalidInput { ref field, .. } => {
                let err = InvalidInputError::new_err(e.0.to_string());
                let field = field.clone();
                Python::attach(|py| {
                    let _ = err.value(py).setattr("field", field);
                });
                err
            }
            other => InvalidInputError::new_err(other.to_string()),
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RacinglineError", py.get_type::<RacinglineError>())?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    Ok(())
}

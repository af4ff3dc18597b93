//! Runs a core computation on a worker thread while the calling thread, holding no GIL, forwards its
//! progress reports to Python and watches for Ctrl-C: a signal sets the stop flag the core polls, and the
//! computation returns its best result so far.

use crate::conversions::panic_error;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

const POLL: Duration = Duration::from_millis(50);

enum Msg<T, P> {
    Progress(P),
    Done(std::thread::Result<T>),
}

/// Runs `work(stop, report)` on a worker thread; `on_progress` receives each report on the calling thread
/// (with the GIL). Returns the work's value and whether Ctrl-C interrupted it (a KeyboardInterrupt from a
/// signal or from `on_progress`); another error of either stops the work and is returned.
pub fn run_interruptible<T: Send, P: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool, &dyn Fn(P)) -> T + Send,
    mut on_progress: impl FnMut(Python<'_>, P) -> PyResult<()>,
) -> PyResult<(T, bool)> {
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<Msg<T, P>>();
    let (outcome, signal) = std::thread::scope(|s| {
        let stop_ref = &stop;
        let progress_tx = tx.clone();
        s.spawn(move || {
            let report = |p: P| {
                let _ = progress_tx.send(Msg::Progress(p));
            };
            let r =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(stop_ref, &report)));
            let _ = tx.send(Msg::Done(r));
        });
        let mut rx = rx;
        let mut signal: Option<PyErr> = None;
        loop {
            let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
            rx = back;
            match got {
                Ok(Msg::Done(o)) => break (o, signal),
                Ok(Msg::Progress(p)) => {
                    // Python code runs in the callback, so Ctrl-C may surface there as KeyboardInterrupt
                    // (and `check_signals` then sees nothing): treat its error like a signal.
                    if let Err(e) = on_progress(py, p) {
                        if signal.is_none() {
                            stop.store(true, Ordering::Relaxed);
                            signal = Some(e);
                        }
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => {
                    let lost: Box<dyn std::any::Any + Send> =
                        Box::new("the worker thread ended without a result");
                    break (Err(lost), signal);
                }
            }
            if signal.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    signal = Some(e);
                }
            }
        }
    });
    let value = outcome.map_err(panic_error)?;
    match signal {
        None => Ok((value, false)),
        Some(e) if e.is_instance_of::<PyKeyboardInterrupt>(py) => Ok((value, true)),
        Some(e) => Err(e),
    }
}

//! Running Rust work for Python: with the GIL released, and with panics caught.
//!
//! Everything that can take long (loading and grounding, planning, validation, μ evaluation,
//! map I/O) goes through [`detached`], so other Python threads run meanwhile; everything goes
//! through a panic guard, so a bug in delkit raises `delkit.InternalError` instead of
//! unwinding into the interpreter. (PyO3 would turn an escaped panic into its own
//! `PanicException`, which derives from `BaseException` and slips past `except Exception`.)
//!
//! A panic caught here prints nothing: Rust's default hook would write "thread panicked at"
//! and, with `RUST_BACKTRACE` set, a backtrace to the interpreter's stderr before the
//! exception is even raised. The guard's hook, installed once, records where the panic
//! happened for the exception's message instead, and hands panics outside a guard (another
//! library's threads) to the hook that was there before.

use crate::error::{Error, Result};
use pyo3::Python;
use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    /// How many guards are running on this thread (guards nest: a guarded call may call
    /// another).
    static GUARDS: Cell<u32> = const { Cell::new(0) };
    /// Where the last panic caught on this thread happened (`file:line:column`).
    static PLACE: RefCell<Option<String>> = const { RefCell::new(None) };
}

static HOOK: Once = Once::new();

/// Installs the guard's panic hook (once per process), in front of whatever hook there was.
fn install_hook() {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if GUARDS.with(Cell::get) > 0 {
                let place = info.location().map(ToString::to_string);
                PLACE.with(|p| *p.borrow_mut() = place);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `work` with the GIL released and any panic turned into [`Error::Panic`].
///
/// `work` must not touch Python objects (the `Send` bound and PyO3's `Ungil` check see to
/// that): convert arguments before, results after.
pub fn detached<T, F>(py: Python<'_>, work: F) -> Result<T>
where
    T: Send,
    F: FnOnce() -> Result<T> + Send,
{
    py.detach(|| guarded(work))
}

/// Runs `work` (with the GIL held) and turns a panic into [`Error::Panic`].
pub fn guarded<T>(work: impl FnOnce() -> Result<T>) -> Result<T> {
    install_hook();
    GUARDS.with(|g| g.set(g.get() + 1));
    let outcome = catch_unwind(AssertUnwindSafe(work));
    GUARDS.with(|g| g.set(g.get() - 1));
    outcome.unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned());
        let message = match PLACE.with(|p| p.borrow_mut().take()) {
            Some(place) => format!("{message} (at {place})"),
            None => message,
        };
        Err(Error::Panic(message))
    })
}

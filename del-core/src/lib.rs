//! Dynamic epistemic logic: Kripke models, event models, product update and knowledge operators.
#![deny(missing_docs)]

//! Cross-crate integration tests live in `tests/`.
#![warn(missing_docs)]

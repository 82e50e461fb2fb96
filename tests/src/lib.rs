//! Shared helpers for the comparison tests.

//! Talus host library.

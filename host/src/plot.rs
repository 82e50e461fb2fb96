//! Figure helpers (plotters with the embedded DejaVu Sans font).

//! Maps: maximum depth over a hillshade (to be written).

//! Boundary-value problems assembled from models: what `costate solve` runs.

//! Landmark identifiers, on their own so that the error type and the observation
//! types can both name them without importing each other.

/// A landmark identifier (a label from the sensor, or one assigned by association).
pub type LandmarkId = u32;

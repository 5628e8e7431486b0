//! What a height sensor gives the runtime: a profile of the ground ahead.

/// A height scan of the ground ahead along the heading: per sample, its horizontal distance ahead of
/// the base origin and the ground's height there in the robot's world frame (placed from its own
/// pose), `None` where the sensor cannot see the ground. A robot's height sensor (a lidar's profile
/// along the heading) or a simulated one gives it; the runtime takes it as it comes
/// ([`crate::Runtime::see_ahead`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeightScan {
    /// The samples' distances ahead (m), increasing.
    pub distances: Vec<f64>,
    /// The ground's height at each (m), `None` where hidden.
    pub heights: Vec<Option<f64>>,
    /// How far ahead the scan is to be read (m): the sensor's range, or less where the path ends
    /// sooner (the ground beyond it is not walked).
    pub reach: f64,
}

//! What binds the timing: the limit that sets the path speed.

/// What limits the timing on a stretch of the path (arms from 0 inside,
/// shown from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Binding {
    /// The velocity limit of an arm.
    Velocity(u8),
    /// The acceleration limit of an arm.
    Acceleration(u8),
    /// The torque limit of an arm.
    Torque(u8),
    /// The TCP speed limit.
    Feed,
    /// The TCP acceleration limit.
    TcpAcceleration,
    /// Braking for what comes later (the controllable set's edge).
    Braking,
}

impl core::fmt::Display for Binding {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Binding::Velocity(k) => write!(f, "velocity of arm {}", k + 1),
            Binding::Acceleration(k) => write!(f, "acceleration of arm {}", k + 1),
            Binding::Torque(k) => write!(f, "torque of arm {}", k + 1),
            Binding::Feed => f.write_str("TCP feed"),
            Binding::TcpAcceleration => f.write_str("TCP acceleration"),
            Binding::Braking => f.write_str("braking ahead"),
        }
    }
}

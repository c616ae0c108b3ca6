//! Layer 2, the formulas: the arm sub-problem, the length equation, the
//! coupled arm's eliminated yaw equation and its roots, closure, structure
//! detection and which IK methods a geometry admits. They take plain data
//! (layer 1) and numbers, never a `Manipulator`.

pub(crate) mod applicability;
pub mod arm;
pub(crate) mod closure;
pub(crate) mod coupled;
pub(crate) mod determinant;
pub(crate) mod length_equation;
pub(crate) mod quartic;
pub(crate) mod structure;
pub(crate) mod trig;
pub(crate) mod trig_roots;
pub(crate) mod yaw_roots;

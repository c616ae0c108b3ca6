//! Layer 4, the solvers: every IK method and the forward kinematics. They
//! take a `&Manipulator` and return values. Below them in this folder, the
//! helpers they share: the home-branch verdict (`branch`), the
//! completion of a solution and the TCP checks (`completion`), the forward
//! residuals (`residuals`).

pub(crate) mod branch;
pub(crate) mod completion;
pub mod fk;
pub mod ik;
pub(crate) mod residuals;

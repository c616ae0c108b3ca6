//! Layer 5, construction: building and validating a [`crate::Manipulator`]
//! (`build`: value checks, structure, home, home's branch and assembly,
//! applicability, the seed table), the built-in presets and the robot file.
//! An `impl` here builds the type that layer 3 defines, so the solvers
//! (layer 4) can take it while its constructor uses them.

pub(crate) mod build;
pub(crate) mod home;
pub mod presets;
mod readings;
pub mod rehome;
#[cfg(feature = "std")]
pub mod robot_file;
pub(crate) mod seeding;

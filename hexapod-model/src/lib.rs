//! The six-legged robot of the paper, shared by both FMUs: its parameters (Tables 1, 2),
//! the leg kinematics and the tripod gait. Nothing here knows about FMI.

pub mod bodies;
pub mod gait;
pub mod kinematics;
pub mod params;

pub use gait::{BodyPose, Gait, GaitParams, GaitState, SUPPORT_SETS};
pub use params::{Geometry, JOINTS, Joint, LEGS};

//! What a robot is: the immutable [`Model`](crate::Model) (kinematic tree, inertias, frames,
//! collision shapes), the [`Data`](crate::Data) workspace sized from it, URDF loading (feature
//! `urdf`) and the task's canonical leg order ([`legs`]).

pub mod data;
pub mod legs;
pub mod model;
#[cfg(feature = "urdf")]
pub mod urdf;

//! Featherstone's rigid-body algorithms over a [`Model`](crate::Model) and its
//! [`Data`](crate::Data) workspace, bottom-up: where the bodies are ([`kinematics`]), what
//! their motion costs ([`rnea`], [`crba`]), how they move under torques ([`aba`]), how points
//! on them move ([`jacobian`]), their energies ([`energy`]), and how a configuration is stepped
//! on its manifold ([`configuration`]); [`all_terms`] fills what a time step needs from one
//! position pass. None of them allocates.

pub mod aba;
pub mod all_terms;
pub mod configuration;
pub mod crba;
pub mod energy;
pub mod jacobian;
pub mod kinematics;
pub mod rnea;

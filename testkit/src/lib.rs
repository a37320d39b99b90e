//! What cojump's tests and benches share, in one dev-only crate (`publish = false`, a
//! dev-dependency of the crates whose tests use it): test code stays out of the shipped
//! crates, and each piece is written once.
//!
//! - [`alloc`]: the counting global allocator of the no-allocation tests;
//! - [`robots`]: the project's robot files, loaded as the tests load them, and a quadruped
//!   URDF generator;
//! - [`bodies`]: free boxes and the scenes the contact tests drop them into;
//! - [`task`]: the standard task parameters and env settings, the Co-jump env of the tests and
//!   the scripted jump recorded step by step;
//! - [`rng`]: the xorshift64* stream of the randomised tests and benches;
//! - [`contact`]: random well-posed contact problems;
//! - [`cli`]: the binary runner and scratch folders of the command-line tests.
#![warn(missing_docs)]

pub mod alloc;
pub mod bodies;
pub mod cli;
pub mod contact;
pub mod rng;
pub mod robots;
pub mod task;

pub use robots::robot;

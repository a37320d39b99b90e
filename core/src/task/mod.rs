//! The Co-jump task (paper §III–IV): reward shaping, and — as they land — observations,
//! phases, success and the scene of one episode.

pub mod tolerance;

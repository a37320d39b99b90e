//! [`Timed`]: a [`PhysicsBackend`] that wraps another and adds the time spent in its `step`
//! calls to a shared [`PhysicsClock`], so that a training loop's env time splits into physics
//! and task code without touching the env. The factory that builds the worlds (one per
//! episode reset) is timed by [`timed_factory`] into the same clock.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use cojump_core::backend::{
    BackendError, ContactReport, DynamicsParams, PhysicsBackend, Scene, StepStats,
};
use cojump_core::spatial::{Force, Vec3};
use cojump_core::Model;

/// Nanoseconds spent in physics, summed over every thread that stepped a [`Timed`] world.
#[derive(Debug, Default)]
pub struct PhysicsClock {
    step_ns: AtomicU64,
    build_ns: AtomicU64,
    steps: AtomicU64,
}

impl PhysicsClock {
    /// A clock at zero, shareable between threads.
    pub fn new() -> Arc<Self> {
        Arc::new(Self::default())
    }

    /// Seconds in `step` calls (all threads together).
    pub fn step_s(&self) -> f64 {
        self.step_ns.load(Ordering::Relaxed) as f64 * 1e-9
    }

    /// Seconds building worlds in the factory (all threads together).
    pub fn build_s(&self) -> f64 {
        self.build_ns.load(Ordering::Relaxed) as f64 * 1e-9
    }

    /// `step` calls so far (substeps of all worlds).
    pub fn steps(&self) -> u64 {
        self.steps.load(Ordering::Relaxed)
    }

    /// Back to zero.
    pub fn reset(&self) {
        self.step_ns.store(0, Ordering::Relaxed);
        self.build_ns.store(0, Ordering::Relaxed);
        self.steps.store(0, Ordering::Relaxed);
    }
}

/// A backend whose `step` calls are timed into a [`PhysicsClock`]; every other call is
/// forwarded unchanged.
pub struct Timed<B> {
    inner: B,
    clock: Arc<PhysicsClock>,
}

impl<B> Timed<B> {
    /// Wraps `inner`, timing into `clock`.
    pub fn new(inner: B, clock: Arc<PhysicsClock>) -> Self {
        Timed { inner, clock }
    }
}

/// Wraps a backend factory: every world it builds is a [`Timed`] one on `clock`, and the
/// build itself is timed into the clock's build seconds.
pub fn timed_factory<B, F>(
    make: F,
    clock: Arc<PhysicsClock>,
) -> impl Fn(&Scene) -> Result<Timed<B>, BackendError> + Clone + Send + Sync + 'static
where
    F: Fn(&Scene) -> Result<B, BackendError> + Clone + Send + Sync + 'static,
{
    move |scene: &Scene| {
        let t = Instant::now();
        let inner = make(scene)?;
        clock
            .build_ns
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        Ok(Timed::new(inner, clock.clone()))
    }
}

impl<B: PhysicsBackend> PhysicsBackend for Timed<B> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn num_robots(&self) -> usize {
        self.inner.num_robots()
    }
    fn model(&self, r: usize) -> &Model {
        self.inner.model(r)
    }
    fn robot_name(&self, r: usize) -> &str {
        self.inner.robot_name(r)
    }
    fn q(&self, r: usize) -> &[f64] {
        self.inner.q(r)
    }
    fn v(&self, r: usize) -> &[f64] {
        self.inner.v(r)
    }
    fn set_state(&mut self, r: usize, q: &[f64], v: &[f64]) -> Result<(), BackendError> {
        self.inner.set_state(r, q, v)
    }
    fn set_gravity(&mut self, g: Vec3) {
        self.inner.set_gravity(g)
    }
    fn set_dynamics_params(&mut self, r: usize, p: &DynamicsParams) -> Result<(), BackendError> {
        self.inner.set_dynamics_params(r, p)
    }
    fn set_joint_torques(&mut self, r: usize, tau: &[f64]) -> Result<(), BackendError> {
        self.inner.set_joint_torques(r, tau)
    }
    fn set_base_wrench(&mut self, r: usize, wrench: &Force) -> Result<(), BackendError> {
        self.inner.set_base_wrench(r, wrench)
    }
    fn step(&mut self, dt: f64) -> Result<StepStats, BackendError> {
        let t = Instant::now();
        let out = self.inner.step(dt);
        self.clock
            .step_ns
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        self.clock.steps.fetch_add(1, Ordering::Relaxed);
        out
    }
    fn contacts(&self, r: usize) -> &ContactReport {
        self.inner.contacts(r)
    }
    fn time(&self) -> f64 {
        self.inner.time()
    }
}

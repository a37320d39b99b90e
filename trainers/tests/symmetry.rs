//! Mirror augmentation (`Symmetry::Augment`): it needs a mirror that fits the env, with the
//! identity for a mirror it is the plain update (each sample counted twice weighs what it
//! weighed once), and with the point mass's y-mirror a policy trained only on starts with
//! `y ≥ 0` becomes mirror-symmetric and reaches the goal from the half it never started in.

mod common;

use cojump_core::task::mirror::SignedPermutation;
use cojump_trainers::{
    EnvMirror, Mode, MultiAgentVecEnv, PpoConfig, Symmetry, TrainError, Trainer,
};
use common::PointEnv;

const HORIZON: u32 = 30;

fn config(mode: Mode, symmetry: Symmetry) -> PpoConfig {
    PpoConfig {
        mode,
        actor_hidden: vec![64, 64],
        critic_hidden: vec![64, 64],
        seed: 1,
        lr_max: 1e-3,
        symmetry,
        ..PpoConfig::default()
    }
}

fn perm(src: &[usize], sign: &[f32]) -> SignedPermutation {
    SignedPermutation::new(src.to_vec(), sign.to_vec()).unwrap()
}

/// The point masses' mirror across the x axis: observations `(x, y, t) → (x, −y, t)`, actions
/// `(ax, ay) → (ax, −ay)`, the state's every `y` negated.
fn y_mirror(agents: usize) -> EnvMirror {
    let sd = 2 * agents + 1;
    let mut sign = vec![1.0; sd];
    for a in 0..agents {
        sign[2 * a + 1] = -1.0;
    }
    EnvMirror {
        observations: vec![perm(&[0, 1, 2], &[1.0, -1.0, 1.0]); agents],
        actions: vec![perm(&[0, 1], &[1.0, -1.0]); agents],
        state: perm(&(0..sd).collect::<Vec<_>>(), &sign),
    }
}

fn identity(agents: usize) -> EnvMirror {
    EnvMirror {
        observations: vec![SignedPermutation::identity(3); agents],
        actions: vec![SignedPermutation::identity(2); agents],
        state: SignedPermutation::identity(2 * agents + 1),
    }
}

#[test]
fn augmenting_needs_a_mirror_that_fits_the_env() {
    let env = PointEnv::new(16, 1, HORIZON, 3);
    let e = Trainer::new(config(Mode::Ppo, Symmetry::Augment), &env).unwrap_err();
    match &e {
        TrainError::Config { field, reason } => {
            assert_eq!(*field, "symmetry");
            assert!(reason.contains("declares no mirror"), "{reason}");
        }
        other => panic!("expected a config error, got {other}"),
    }
    let mut env = PointEnv::new(16, 1, HORIZON, 3);
    let mut m = y_mirror(1);
    m.actions[0] = perm(&[0, 1, 2], &[1.0, 1.0, 1.0]);
    env.mirror = Some(m);
    let e = Trainer::new(config(Mode::Ppo, Symmetry::Augment), &env).unwrap_err();
    assert!(e.to_string().contains("3 entries"), "{e}");
    // Without augmentation the mirror is not read.
    Trainer::new(config(Mode::Ppo, Symmetry::None), &env).unwrap();
    // The state map is checked only where a critic reads the state.
    let mut env = PointEnv::new(16, 2, HORIZON, 3);
    let mut m = y_mirror(2);
    m.state = SignedPermutation::identity(1);
    env.mirror = Some(m);
    let e = Trainer::new(config(Mode::Mappo, Symmetry::Augment), &env).unwrap_err();
    assert!(
        e.to_string().contains("maps 1 entries for a state of 5"),
        "{e}"
    );
    Trainer::new(config(Mode::Ippo, Symmetry::Augment), &env).unwrap();
}

/// The largest difference between two trainers' actor and critic parameters, relative to the
/// largest parameter.
fn param_gap(a: &Trainer, b: &Trainer) -> f32 {
    let mut gap = 0.0f32;
    let mut size = 0.0f32;
    for (x, y) in a.agents().iter().zip(b.agents()) {
        for (p, q) in [
            (x.actor.params(), y.actor.params()),
            (x.critic.params(), y.critic.params()),
            (&x.log_std[..], &y.log_std[..]),
        ] {
            for (u, v) in p.iter().zip(q) {
                gap = gap.max((u - v).abs());
                size = size.max(u.abs());
            }
        }
    }
    gap / size
}

#[test]
fn an_identity_mirror_counts_each_sample_twice_at_the_same_weight() {
    for (mode, agents) in [(Mode::Ppo, 1), (Mode::Mappo, 2)] {
        let mut plain_env = PointEnv::new(32, agents, HORIZON, 5);
        let mut aug_env = plain_env.clone();
        aug_env.mirror = Some(identity(agents));
        let mut plain = Trainer::new(config(mode, Symmetry::None), &plain_env).unwrap();
        let mut aug = Trainer::new(config(mode, Symmetry::Augment), &aug_env).unwrap();
        // A real mirror moves the networks elsewhere: the yardstick for "the same".
        let mut mirrored_env = plain_env.clone();
        mirrored_env.mirror = Some(y_mirror(agents));
        let mut mirrored = Trainer::new(config(mode, Symmetry::Augment), &mirrored_env).unwrap();
        for _ in 0..3 {
            let s = plain.iterate(&mut plain_env).unwrap();
            let t = aug.iterate(&mut aug_env).unwrap();
            mirrored.iterate(&mut mirrored_env).unwrap();
            for (x, y) in s.agents.iter().zip(&t.agents) {
                let close = |u: f64, v: f64, what: &str| {
                    let ok = (u - v).abs() <= 1e-4 * u.abs().max(1e-6);
                    assert!(ok, "{mode:?} {what}: {u} / {v}");
                };
                close(x.kl, y.kl, "kl");
                close(x.value_loss, y.value_loss, "value loss");
                // Adam would hide doubled gradients from the parameters; the loss and the
                // pre-clip gradient norm do not.
                close(x.policy_loss, y.policy_loss, "policy loss");
                close(x.grad_norm, y.grad_norm, "grad norm");
            }
        }
        let same = param_gap(&plain, &aug);
        let other = param_gap(&plain, &mirrored);
        println!("{mode:?}: identity mirror {same:.2e}, y mirror {other:.2e}");
        assert!(
            same < 1e-4,
            "{mode:?}: the identity mirror moved the networks by {same}"
        );
        assert!(
            other > 100.0 * same,
            "{mode:?}: the y mirror changed nothing ({other})"
        );
    }
}

/// Mean deterministic return over one episode of 256 envs started in `half`, and the policy's
/// mean mirror error `‖μ(M o) − M μ(o)‖` over those starts.
fn eval_half(trainer: &mut Trainer, half: bool) -> (f64, f64) {
    let n = 256;
    let mut env = PointEnv::new(n, 1, HORIZON, 77);
    env.half = Some(half);
    env.reset().unwrap();
    let m = y_mirror(1);
    let mut obs_m = vec![0.0f32; n * 3];
    m.observations[0].apply_rows(env.obs(0), &mut obs_m);
    let mut mu = vec![0.0f32; n * 2];
    let mut mu_m = vec![0.0f32; n * 2];
    trainer.act_mean(0, env.obs(0), &mut mu).unwrap();
    trainer.act_mean(0, &obs_m, &mut mu_m).unwrap();
    let mut mirrored_mu = vec![0.0f32; n * 2];
    m.actions[0].apply_rows(&mu, &mut mirrored_mu);
    let err = mirrored_mu
        .chunks_exact(2)
        .zip(mu_m.chunks_exact(2))
        .map(|(a, b)| f64::from(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()))
        .sum::<f64>()
        / n as f64;
    let mut act = vec![0.0f32; n * 2];
    let mut ret = 0.0;
    for _ in 0..HORIZON {
        trainer.act_mean(0, env.obs(0), &mut act).unwrap();
        env.step(&[&act]).unwrap();
        ret += env.rewards(0).iter().sum::<f64>();
    }
    (ret / n as f64, err)
}

#[test]
fn augmentation_teaches_the_half_the_rollouts_never_start_in() {
    let mut results = Vec::new();
    for symmetry in [Symmetry::None, Symmetry::Augment] {
        let mut env = PointEnv::new(64, 1, HORIZON, 11);
        env.half = Some(true);
        env.mirror = Some(y_mirror(1));
        env.reset().unwrap();
        let mut trainer = Trainer::new(config(Mode::Ppo, symmetry), &env).unwrap();
        for _ in 0..40 {
            trainer.iterate(&mut env).unwrap();
        }
        let (seen, err_seen) = eval_half(&mut trainer, true);
        let (unseen, err_unseen) = eval_half(&mut trainer, false);
        println!(
            "{symmetry:?}: return {seen:.2} from y ≥ 0 (trained), {unseen:.2} from y ≤ 0; \
             mirror error {err_seen:.3} / {err_unseen:.3}"
        );
        results.push((seen, unseen, err_seen));
    }
    let (plain, aug) = (results[0], results[1]);
    // Both learn the half they train in (random actions: about −25, the goal about −1.6).
    assert!(plain.0 > -4.0 && aug.0 > -4.0, "{plain:?} {aug:?}");
    // The augmented policy is nearly its own mirror image, the plain one is not.
    assert!(
        aug.2 < 0.5 * plain.2,
        "mirror error {} against {}",
        aug.2,
        plain.2
    );
    // And it reaches the goal from the unseen half as from the seen one.
    assert!(
        aug.1 > -4.0 && aug.1 > plain.1,
        "unseen half: {} against {}",
        aug.1,
        plain.1
    );
}

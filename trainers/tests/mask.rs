//! `mask_ignored_actions`: samples whose actions the env ignored leave the policy alone.

mod common;

use cojump_trainers::{Mode, PpoConfig, Trainer};
use common::PointEnv;

/// (actor parameters and log-std, critic parameters) of every agent.
fn params(t: &Trainer) -> (Vec<Vec<f32>>, Vec<Vec<f32>>) {
    let ag = t.agents();
    (
        ag.iter()
            .flat_map(|a| [a.actor.params().to_vec(), a.log_std.clone()])
            .collect(),
        ag.iter().map(|a| a.critic.params().to_vec()).collect(),
    )
}

#[test]
fn ignored_actions_leave_the_policy_alone_when_masked() {
    for mode in [Mode::Mappo, Mode::Ippo] {
        let run = |mask: bool| {
            let mut env = PointEnv::new(16, 2, 12, 4);
            env.ignored = Some(vec![true; 16]);
            let mut cfg = PpoConfig {
                mode,
                actor_hidden: vec![16, 8],
                critic_hidden: vec![16],
                ..PpoConfig::default()
            };
            // An entropy bonus too: it must not move the log-std on masked samples alone.
            cfg.entropy_coef = 0.01;
            cfg.mask_ignored_actions = mask;
            let mut t = Trainer::new(cfg, &env).unwrap();
            let before = params(&t);
            t.iterate(&mut env).unwrap();
            (before, params(&t))
        };
        let (before, masked) = run(true);
        assert_eq!(
            before.0, masked.0,
            "{mode:?}: the policy moved on ignored actions"
        );
        assert_ne!(before.1, masked.1, "{mode:?}: the critic did not learn");
        let (before, unmasked) = run(false);
        assert_ne!(
            before.0, unmasked.0,
            "{mode:?}: without the mask the policy moves"
        );
    }
}

//! `cojump task`: what a task config defines — sizes and layouts, reward terms and weights,
//! curricula, randomisation — as JSON, or the fully resolved config as TOML.

use cojump_core::curriculum::{CurriculumSet, TaskParams};
use cojump_core::legs::{LEGS, PARTS};
use cojump_core::task::observation::{ObsLayout, StateLayout, ACTION_DIM, OBS_DIM, STATE_DIM};
use cojump_core::task::reward::{Group, RewardTerms, Term, N_TERMS};
use serde_json::{json, Value};

use super::CliError;
use crate::config::TaskConfig;

fn range(name: &str, r: std::ops::Range<usize>, what: &str) -> Value {
    json!({ "name": name, "start": r.start, "end": r.end, "what": what })
}

/// The observation layout (`o ∈ R⁵²`).
pub fn observation_layout() -> Value {
    json!([
        range(
            "base_ang_vel",
            ObsLayout::BASE_ANG_VEL,
            "base angular velocity, base frame, rad/s"
        ),
        range(
            "projected_gravity",
            ObsLayout::PROJECTED_GRAVITY,
            "gravity direction, base frame, unit"
        ),
        range(
            "joint_pos",
            ObsLayout::JOINT_POS,
            "joint angles minus the default pose, canonical order, rad"
        ),
        range(
            "joint_vel",
            ObsLayout::JOINT_VEL,
            "joint velocities, canonical order, rad/s"
        ),
        range(
            "prev_action",
            ObsLayout::PREV_ACTION,
            "the previous applied action u_{t-1}"
        ),
        range(
            "command_vel_xy",
            ObsLayout::COMMAND_VEL_XY,
            "commanded horizontal base velocity, heading frame, m/s"
        ),
        range(
            "command_yaw",
            ObsLayout::COMMAND_YAW..ObsLayout::COMMAND_YAW + 1,
            "yaw target minus current heading, wrapped, rad"
        ),
        range(
            "command_height",
            ObsLayout::COMMAND_HEIGHT..ObsLayout::COMMAND_HEIGHT + 1,
            "reference base height, world z, m"
        ),
        range(
            "target_pos",
            ObsLayout::TARGET_POS,
            "platform centre minus base position, heading frame, m"
        ),
        range(
            "target_size",
            ObsLayout::TARGET_SIZE,
            "platform size x, y, height, m"
        ),
    ])
}

/// The centralized-state layout (`s ∈ R¹⁰⁷`).
pub fn state_layout() -> Value {
    json!([
        range(
            "obs_launcher",
            StateLayout::OBS_LAUNCHER,
            "Robot L's observation"
        ),
        range(
            "obs_jumper",
            StateLayout::OBS_JUMPER,
            "Robot J's observation"
        ),
        range(
            "rel_position",
            StateLayout::POS_DIFF,
            "p_L − p_J, world frame, m"
        ),
    ])
}

/// The whole description of `cfg` (`cojump task --config`).
pub fn describe(cfg: &TaskConfig) -> Result<Value, CliError> {
    let joints: Vec<String> = LEGS
        .iter()
        .flat_map(|l| PARTS.iter().map(move |j| format!("{l}_{j}")))
        .collect();
    let wl = cfg.env.reward.launcher.to_array();
    let wj = cfg.env.reward.jumper.to_array();
    let terms: Vec<Value> = (0..N_TERMS)
        .map(|i| {
            json!({
                "term": RewardTerms::NAMES[i],
                "group": match Term::group_of(i) {
                    Group::Regu => "regularization",
                    Group::Task => "task",
                    Group::Coop => "cooperation",
                },
                "launcher": wl[i],
                "jumper": wj[i],
            })
        })
        .collect();
    let set = CurriculumSet::new(cfg.curriculum.clone())?;
    let curricula: Vec<Value> = set
        .curricula()
        .iter()
        .map(|c| {
            json!({
                "name": c.name(),
                "enabled": c.enabled(),
                "stages": c.num_stages(),
                "now": c.describe(),
            })
        })
        .collect();
    let final_params: TaskParams = CurriculumSet::new(cfg.curriculum.finished())?.params();
    Ok(json!({
        "name": cfg.name,
        "description": cfg.description,
        "robots": to_json(&cfg.robots),
        "policy_dt": cfg.env.policy_dt(),
        "substeps": cfg.env.substeps,
        "dt": cfg.env.dt,
        "observation": { "dim": OBS_DIM, "layout": observation_layout() },
        "state": { "dim": STATE_DIM, "layout": state_layout() },
        "action": {
            "dim": ACTION_DIM,
            "joint_order": joints,
            "target": "q* = q_default + action_scale * clip(u, ±action_clip)",
            "action_clip": cfg.env.action_clip,
            "launcher": to_json(&cfg.env.launcher),
            "jumper": to_json(&cfg.env.jumper),
        },
        "rewards": {
            "terms": terms,
            "alpha": to_json(&cfg.env.reward.alpha),
            "options": to_json(&cfg.env.reward.options),
        },
        "success": to_json(&cfg.env.success),
        "curriculum": {
            "sequential": cfg.curriculum.sequential,
            "curricula": curricula,
            "settings": to_json(&cfg.curriculum),
            "initial_params": to_json(&set.params()),
            "final_params": to_json(&final_params),
        },
        "randomization": to_json(&cfg.env.randomization),
        "geometry": {
            "target_standoff": cfg.env.target_standoff,
            "platform_size": cfg.env.platform_size,
            "apex_clearance": cfg.env.apex_clearance,
        },
    }))
}

fn to_json<T: serde::Serialize>(v: &T) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

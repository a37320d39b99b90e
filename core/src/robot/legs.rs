//! The canonical joint order of the Co-jump task: legs FL, FR, RL, RR, each hip, thigh, calf
//! (Isaac Gym order), read off joint names — never off positions in the file.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::error::{CoreError, Result};
use crate::model::Model;

/// Leg codes in canonical order.
pub const LEGS: [&str; 4] = ["FL", "FR", "RL", "RR"];
/// Joint roles in canonical order.
pub const PARTS: [&str; 3] = ["hip", "thigh", "calf"];

/// Name of canonical slot `i` (0..12), e.g. `"FL_thigh"`.
pub fn slot_name(i: usize) -> String {
    format!("{}_{}", LEGS[i / 3], PARTS[i % 3])
}

/// Where each canonical slot lives in the model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LegMap {
    /// Joint index of each slot.
    pub joints: [usize; 12],
    /// Index in `q` of each slot.
    pub idx_q: [usize; 12],
    /// Index in `v` of each slot.
    pub idx_v: [usize; 12],
}

/// Which leg a joint name belongs to: tokens like `FL`, `LF`, `front_left`; `H` (hind) and `B`
/// (back) count as rear.
fn leg_of(tokens: &[String]) -> Option<usize> {
    let mut hits = Vec::new();
    for t in tokens {
        let code = match t.as_str() {
            "fl" | "lf" => Some(0),
            "fr" | "rf" => Some(1),
            "rl" | "lr" | "hl" | "lh" | "bl" | "lb" => Some(2),
            "rr" | "hr" | "rh" | "br" | "rb" => Some(3),
            _ => None,
        };
        if let Some(c) = code {
            hits.push(c);
        }
    }
    if hits.is_empty() {
        let front = tokens.iter().any(|t| t == "front");
        let rear = tokens
            .iter()
            .any(|t| t == "rear" || t == "hind" || t == "back");
        let left = tokens.iter().any(|t| t == "left");
        let right = tokens.iter().any(|t| t == "right");
        return match (front, rear, left, right) {
            (true, false, true, false) => Some(0),
            (true, false, false, true) => Some(1),
            (false, true, true, false) => Some(2),
            (false, true, false, true) => Some(3),
            _ => None,
        };
    }
    hits.dedup();
    if hits.len() == 1 {
        Some(hits[0])
    } else {
        None
    }
}

/// Which role a joint name has: hip (ab/adduction), thigh (hip flexion), calf (knee).
fn part_of(tokens: &[String]) -> Option<usize> {
    let mut found = None;
    for t in tokens {
        let p = match t.as_str() {
            "hip" | "abad" | "haa" | "abduction" => Some(0),
            "thigh" | "hfe" | "upper" => Some(1),
            "calf" | "knee" | "kfe" | "lower" | "shank" => Some(2),
            _ => None,
        };
        match (found, p) {
            (None, Some(p)) => found = Some(p),
            (Some(a), Some(b)) if a != b => return None,
            _ => {}
        }
    }
    found
}

fn tokens(name: &str) -> Vec<String> {
    name.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|t| !t.is_empty())
        .map(|t| t.to_ascii_lowercase())
        .collect()
}

impl LegMap {
    /// Maps every canonical slot to exactly one 1-dof joint by name.
    pub fn new(model: &Model) -> Result<Self> {
        let mut joints = [usize::MAX; 12];
        for (ji, j) in model.joints.iter().enumerate() {
            if j.dims().1 != 1 {
                continue;
            }
            let t = tokens(&j.name);
            let (Some(leg), Some(part)) = (leg_of(&t), part_of(&t)) else {
                continue;
            };
            let slot = leg * 3 + part;
            if joints[slot] != usize::MAX {
                return Err(CoreError::LegMapping {
                    slot: slot_name(slot),
                    reason: format!(
                        "both \"{}\" and \"{}\" match",
                        model.joints[joints[slot]].name, j.name
                    ),
                });
            }
            joints[slot] = ji;
        }
        if let Some(slot) = joints.iter().position(|&j| j == usize::MAX) {
            let names: Vec<&str> = model.actuated_joint_names();
            return Err(CoreError::LegMapping {
                slot: slot_name(slot),
                reason: format!(
                    "no joint name matches (expected e.g. \"{}_joint\"; joints are: {})",
                    slot_name(slot),
                    names.join(", ")
                ),
            });
        }
        let mut idx_q = [0; 12];
        let mut idx_v = [0; 12];
        for s in 0..12 {
            idx_q[s] = model.joints[joints[s]].idx_q;
            idx_v[s] = model.joints[joints[s]].idx_v;
        }
        Ok(LegMap {
            joints,
            idx_q,
            idx_v,
        })
    }

    /// Copies the 12 canonical joint values out of a model-ordered `v`-sized vector.
    pub fn gather_v(&self, v: &[f64], out: &mut [f64; 12]) {
        for s in 0..12 {
            out[s] = v[self.idx_v[s]];
        }
    }

    /// Writes 12 canonical joint values into a model-ordered `v`-sized vector.
    pub fn scatter_v(&self, values: &[f64; 12], v: &mut [f64]) {
        for s in 0..12 {
            v[self.idx_v[s]] = values[s];
        }
    }

    /// Canonical slot names, for reports.
    pub fn slot_names() -> Vec<String> {
        (0..12).map(slot_name).collect::<Vec<_>>()
    }

    /// `"FL_thigh"`-style name of the joint in slot `s`.
    pub fn joint_name<'m>(&self, model: &'m Model, s: usize) -> &'m str {
        model.joints[self.joints[s]].name.as_str()
    }
}

//! The time-step recipe, stage by stage (see the crate docs for the equations).

use cojump_core::all_terms::all_terms;
use cojump_core::backend::{BackendError, BodyRole, StepStats};
use cojump_core::configuration::integrate;
use cojump_core::contact::solver::{ContactProblem, ContactSolver, SolveStats, SolveStatus};
use cojump_core::contact::RowKind;
use cojump_core::crba::solve_mass_matrix;
use cojump_core::spatial::Vec3;
use cojump_core::Model;
use nalgebra::DMatrix;

use crate::collision::{detect, tangents, Contact, ContactKey, Other};
use crate::{NativeBackend, SolverChoice};

/// What a constraint block stands for.
#[derive(Clone, Copy, Debug)]
enum Block {
    /// Contact `i` of `contacts`, rows n, t1, t2.
    Contact(usize),
    /// A joint limit: robot, dof, +1 for a lower limit (q̇ ≥ …), −1 for an upper one.
    Limit(usize, usize, f64),
}

/// One robot's part of a block's rows. A row of `J` is nonzero only on the support path of
/// the body it acts on, `chain = [leaf, its ancestors…]` (descending dofs, ending at the root),
/// and so is the same row of `W = D^{-1/2} L⁻ᵀ Jᵀ`, since `L⁻ᵀ` only moves entries to
/// ancestors: rows are stored compactly along that chain (about half of a robot's dofs for a
/// foot).
#[derive(Clone, Copy, Debug, Default)]
struct Side {
    robot: usize,
    /// The chain is `Workspace::chain[at..at + len]`.
    at: usize,
    len: usize,
    /// Row k of the block along the chain: `jv[val + k len..][..len]` (and `wv` for `W`).
    val: usize,
}

/// Where a block's rows live: its first row, row count, and its sides (robot a, then robot b
/// for a robot–robot contact).
#[derive(Clone, Copy, Debug, Default)]
struct Layout {
    row: usize,
    nrows: usize,
    sides: [Side; 2],
    nsides: usize,
}

impl Layout {
    fn sides(&self) -> &[Side] {
        &self.sides[..self.nsides]
    }
}

/// Buffers reused across steps; they grow to the largest problem seen and then stay.
pub(crate) struct Workspace {
    contacts: Vec<Contact>,
    /// World placement and speed bound of every robot geometry (collision scratch).
    placed: Vec<(cojump_core::spatial::Se3, f64)>,
    /// The tangent pair of each contact of `contacts`.
    tangents: Vec<(Vec3, Vec3)>,
    blocks: Vec<Block>,
    /// Rows of each block of `blocks`.
    layout: Vec<Layout>,
    rows: Vec<RowKind>,
    /// Support chains of the sides (dofs of their robot).
    chain: Vec<usize>,
    /// Rows of `J` and of `W` along the chains (see [`Side`]).
    jv: Vec<f64>,
    wv: Vec<f64>,
    /// `√D` of each robot's mass factor (stacked dofs).
    d_sqrt: Vec<f64>,
    a: DMatrix<f64>,
    r: Vec<f64>,
    b: Vec<f64>,
    lambda: Vec<f64>,
    v_free: Vec<f64>,
    v_now: Vec<f64>,
    tmp: Vec<f64>,
    /// Previous step's impulses by contact key, for warm starts.
    warm: Vec<(ContactKey, [f64; 3])>,
    warm_next: Vec<(ContactKey, [f64; 3])>,
    q_backup: Vec<Vec<f64>>,
    v_backup: Vec<Vec<f64>>,
    /// The last step's `dt` (impulses of `lambda` are over it).
    last_dt: f64,
}

impl Workspace {
    /// Buffers for `nv_total` stacked dofs and `geoms` robot collision shapes.
    pub(crate) fn new(nv_total: usize, geoms: usize) -> Self {
        let cap = 48;
        Workspace {
            contacts: Vec::with_capacity(64),
            placed: Vec::with_capacity(geoms),
            tangents: Vec::with_capacity(64),
            blocks: Vec::with_capacity(64),
            layout: Vec::with_capacity(64),
            rows: Vec::with_capacity(64),
            chain: Vec::with_capacity(64 * nv_total),
            jv: Vec::with_capacity(cap * nv_total),
            wv: Vec::with_capacity(cap * nv_total),
            d_sqrt: vec![0.0; nv_total],
            a: DMatrix::zeros(0, 0),
            r: Vec::with_capacity(cap),
            b: Vec::with_capacity(cap),
            lambda: Vec::with_capacity(cap),
            v_free: vec![0.0; nv_total],
            v_now: vec![0.0; nv_total],
            tmp: vec![0.0; nv_total],
            warm: Vec::with_capacity(64),
            warm_next: Vec::with_capacity(64),
            q_backup: Vec::new(),
            v_backup: Vec::new(),
            last_dt: 0.0,
        }
    }

    /// A side of `nrows` zero rows on robot `robot` along the support chain of dof `leaf`
    /// (`None`: a body without dofs, e.g. the universe).
    fn push_side(
        &mut self,
        model: &Model,
        robot: usize,
        leaf: Option<usize>,
        nrows: usize,
    ) -> Side {
        let at = self.chain.len();
        if let Some(leaf) = leaf {
            let s = &model.dof_ancestor_start;
            self.chain.push(leaf);
            self.chain
                .extend_from_slice(&model.dof_ancestors[s[leaf]..s[leaf + 1]]);
        }
        let len = self.chain.len() - at;
        let val = self.jv.len();
        self.jv.resize(val + nrows * len, 0.0);
        Side {
            robot,
            at,
            len,
            val,
        }
    }

    /// `(row k of the block) · v` over the stacked dofs, summed in ascending dof order.
    fn row_dot(&self, robots: &[crate::Robot], l: &Layout, k: usize, v: &[f64]) -> f64 {
        let mut sides = l.sides;
        if l.nsides == 2 && robots[sides[1].robot].offset < robots[sides[0].robot].offset {
            sides.swap(0, 1);
        }
        let mut s = 0.0;
        for sd in &sides[..l.nsides] {
            let off = robots[sd.robot].offset;
            let row = &self.jv[sd.val + k * sd.len..][..sd.len];
            let chain = &self.chain[sd.at..sd.at + sd.len];
            let v = &v[off..];
            for (j, d) in row.iter().rev().zip(chain.iter().rev()) {
                s += j * v[*d];
            }
        }
        s
    }
}

/// `acc[ki][kj] += (row ki of W on side i) · (row kj on side j)` over each `(side i, side j,
/// common tail)` of `meet`, for blocks of `NI` and `NJ` rows: one pass over the tail for all
/// the block pair's entries, each summed root first (ascending dofs) as a dense product would.
fn tail_dots<const NI: usize, const NJ: usize>(
    wv: &[f64],
    meet: &[(Side, Side, usize)],
    acc: &mut [[f64; 3]; 3],
) {
    for (si, sj, common) in meet {
        let wi = &wv[si.val..si.val + NI * si.len];
        let wj = &wv[sj.val..sj.val + NJ * sj.len];
        for u in 1..=*common {
            let xi: [f64; NI] = core::array::from_fn(|k| wi[k * si.len + si.len - u]);
            let xj: [f64; NJ] = core::array::from_fn(|k| wj[k * sj.len + sj.len - u]);
            for ki in 0..NI {
                for kj in 0..NJ {
                    acc[ki][kj] += xi[ki] * xj[kj];
                }
            }
        }
    }
}

/// Turns the `N` rows `x[k len..][..len]` of `J` along `chain` (`len = chain.len()`) into rows
/// of `W = D^{-1/2} L⁻ᵀ Jᵀ`, with `h` the robot's factor (column-major, `nv` × `nv`) and
/// `d_sqrt` its `√D`: the rows of a block share each factor entry, so it is read once for all.
fn half_solve<const N: usize>(
    x: &mut [f64],
    chain: &[usize],
    h: &[f64],
    nv: usize,
    d_sqrt: &[f64],
) {
    let len = chain.len();
    for t in 0..len {
        let xt: [f64; N] = core::array::from_fn(|k| x[k * len + t]);
        if xt.iter().all(|&v| v == 0.0) {
            continue;
        }
        let dk = chain[t];
        for u in t + 1..len {
            let f = h[dk + chain[u] * nv];
            for (k, xk) in xt.iter().enumerate() {
                x[k * len + u] -= f * xk;
            }
        }
    }
    for (t, d) in chain.iter().enumerate() {
        let d = d_sqrt[*d];
        for k in 0..N {
            x[k * len + t] /= d;
        }
    }
}

/// The last dof of joint `joint` (the leaf of its support chain), `None` for the universe.
fn leaf_dof(model: &Model, joint: usize) -> Option<usize> {
    let j = &model.joints[joint];
    let nv = j.dims().1;
    (joint != 0 && nv > 0).then(|| j.idx_v + nv - 1)
}

pub(crate) fn make_solver(choice: SolverChoice) -> Box<dyn ContactSolver + Send> {
    match choice {
        SolverChoice::Fast => Box::new(cojump_core::contact::solver::PgsSolver::new(64)),
        #[cfg(feature = "clarabel")]
        SolverChoice::Clarabel => Box::new(cojump_core::contact::clarabel::ClarabelSolver::new()),
    }
}

/// Normal-row stabilisation: a gap may close within the step (speculative contact), a
/// penetration beyond the slop recovers at a bounded speed.
fn stabilization(depth: f64, dt: f64, s: &crate::NativeSettings) -> f64 {
    if depth < 0.0 {
        -depth / dt
    } else if depth > s.slop {
        -(s.stabilization * (depth - s.slop) / dt).min(s.max_correction_velocity)
    } else {
        0.0
    }
}

pub(crate) fn step(w: &mut NativeBackend, dt: f64) -> Result<StepStats, BackendError> {
    let ws = &mut w.work;
    let settings = w.settings;
    // Stage 1–2: dynamics of each robot and its free velocity.
    ws.q_backup.resize(w.robots.len(), Vec::new());
    ws.v_backup.resize(w.robots.len(), Vec::new());
    for (i, r) in w.robots.iter_mut().enumerate() {
        ws.q_backup[i].clear();
        ws.q_backup[i].extend_from_slice(&r.q);
        ws.v_backup[i].clear();
        ws.v_backup[i].extend_from_slice(&r.v);
        let m = &r.model;
        let nv = m.nv;
        // Bias, M and its factor, and the world placements, motion subspaces and body
        // velocities (for collision and contact Jacobians), from one position pass.
        all_terms(m, &mut r.data, &r.q, &r.v)?;
        let rhs = &mut ws.tmp[..nv];
        rhs.copy_from_slice(r.data.tau.as_slice());
        // Generalised force of the base wrench: τ_k = s_k · (wrench about the world origin).
        let p = r.data.x_world_joint[1].translation;
        let wrench = cojump_core::Force::new(
            r.wrench.linear,
            r.wrench.angular + p.cross(&r.wrench.linear),
        );
        for k in 0..6 {
            rhs[k] = r.data.s_world[k].dot(&wrench) - rhs[k];
        }
        for j in m.joints.iter().skip(2) {
            let d = j.idx_v;
            rhs[d] = r.tau[d - 6] - j.damping * r.v[d] - rhs[d];
        }
        solve_mass_matrix(m, &r.data, rhs)?;
        for d in 0..nv {
            r.v_free[d] = r.v[d] + dt * rhs[d];
            ws.v_free[r.offset + d] = r.v_free[d];
            ws.v_now[r.offset + d] = r.v[d];
            ws.d_sqrt[r.offset + d] = r.data.mass_factor[(d, d)].sqrt();
        }
    }

    // Stage 3: contacts and joint-limit rows.
    detect(
        &w.robots,
        &w.statics,
        &w.pairs,
        settings.margin,
        dt,
        &mut ws.placed,
        &mut ws.contacts,
    );
    ws.blocks.clear();
    ws.rows.clear();
    for i in 0..ws.contacts.len() {
        ws.blocks.push(Block::Contact(i));
    }
    for (ri, r) in w.robots.iter().enumerate() {
        for j in r.model.joints.iter().skip(2) {
            let q = r.q[j.idx_q];
            // The margin grows with the distance the joint could travel this step, so a fast
            // joint cannot jump over its limit between two checks.
            let reach = settings.limit_margin + 2.0 * dt * r.v_free[j.idx_v].abs();
            if q - j.limits.lower < reach {
                ws.blocks.push(Block::Limit(ri, j.idx_v, 1.0));
            }
            if j.limits.upper - q < reach {
                ws.blocks.push(Block::Limit(ri, j.idx_v, -1.0));
            }
        }
    }
    ws.layout.clear();
    ws.tangents.clear();
    ws.chain.clear();
    ws.jv.clear();
    ws.b.clear();
    ws.r.clear();

    // Stage 4: rows of J along their support chains, b, friction coefficients.
    let mut row = 0;
    for bi in 0..ws.blocks.len() {
        match ws.blocks[bi] {
            Block::Contact(ci) => {
                let c = ws.contacts[ci];
                let n = c.point.normal;
                let (t1, t2) = tangents(&n);
                ws.tangents.push((t1, t2));
                let dirs = [n, t1, t2];
                let mut l = Layout {
                    row,
                    nrows: 3,
                    ..Layout::default()
                };
                // J of the point on one side: n, t1, t2 dotted with the point's velocity
                // per unit speed of each support dof.
                let side = |ws: &mut Workspace, ri: usize, joint: usize, sign: f64| -> Side {
                    let robot = &w.robots[ri];
                    let leaf = leaf_dof(&robot.model, joint);
                    let sd = ws.push_side(&robot.model, ri, leaf, 3);
                    for t in 0..sd.len {
                        let d = ws.chain[sd.at + t];
                        let lin = robot.data.s_world[d].linear_at(&c.point.position);
                        for (k, dir) in dirs.iter().enumerate() {
                            ws.jv[sd.val + k * sd.len + t] = sign * dir.dot(&lin);
                        }
                    }
                    sd
                };
                let ra = &w.robots[c.robot];
                l.sides[0] = side(ws, c.robot, ra.geoms[c.geom].joint, 1.0);
                l.nsides = 1;
                let mu_other = match c.other {
                    Other::Static(s) => w.statics[s].friction,
                    Other::Robot(rb, gb) => {
                        let robot_b = &w.robots[rb];
                        l.sides[1] = side(ws, rb, robot_b.geoms[gb].joint, -1.0);
                        l.nsides = 2;
                        robot_b.params.friction
                    }
                };
                let dot = |k: usize, v: &[f64]| ws.row_dot(&w.robots, &l, k, v);
                let slip = (dot(1, &ws.v_now).powi(2) + dot(2, &ws.v_now).powi(2)).sqrt();
                let mine = ra.params.friction;
                let mu = if slip < settings.stick_velocity {
                    0.5 * (mine.static_mu + mu_other.static_mu)
                } else {
                    0.5 * (mine.dynamic_mu + mu_other.dynamic_mu)
                };
                let bn = dot(0, &ws.v_free) + stabilization(c.point.depth, dt, &settings);
                let bt1 = dot(1, &ws.v_free);
                let bt2 = dot(2, &ws.v_free);
                ws.rows.push(RowKind::Cone { mu });
                ws.b.extend_from_slice(&[bn, bt1, bt2]);
                ws.layout.push(l);
                row += 3;
            }
            Block::Limit(ri, dof, sign) => {
                let r = &w.robots[ri];
                let sd = ws.push_side(&r.model, ri, Some(dof), 1);
                ws.jv[sd.val] = sign;
                ws.layout.push(Layout {
                    row,
                    nrows: 1,
                    sides: [sd, Side::default()],
                    nsides: 1,
                });
                let j = &r.model.joints[r.model.dof_joint[dof]];
                let q = r.q[j.idx_q];
                let gap = if sign > 0.0 {
                    q - j.limits.lower
                } else {
                    j.limits.upper - q
                };
                ws.rows.push(RowKind::Unilateral);
                ws.b.push(sign * ws.v_free[r.offset + dof] + stabilization(-gap, dt, &settings));
                row += 1;
            }
        }
    }
    let m_rows = row;

    // Delassus A = J M⁻¹ Jᵀ = W Wᵀ with the rows of W = D^{-1/2} L⁻ᵀ (rows of J) from the
    // factor M = Lᵀ D L (MuJoCo's "solveM2"): half a solve per row, along the row's chain
    // only (the ancestors of chain[t] are chain[t + 1..]).
    ws.wv.clear();
    ws.wv.extend_from_slice(&ws.jv);
    for l in &ws.layout {
        for sd in l.sides() {
            let r = &w.robots[sd.robot];
            let nv = r.model.nv;
            let h = r.data.mass_factor.as_slice();
            let chain = &ws.chain[sd.at..sd.at + sd.len];
            let x = &mut ws.wv[sd.val..sd.val + l.nrows * sd.len];
            let d_sqrt = &ws.d_sqrt[r.offset..r.offset + nv];
            if l.nrows == 3 {
                half_solve::<3>(x, chain, h, nv, d_sqrt);
            } else {
                half_solve::<1>(x, chain, h, nv, d_sqrt);
            }
        }
    }
    if ws.a.nrows() != m_rows {
        // Reshape in place: the column-major buffer keeps its capacity, so a changing
        // contact count does not allocate once the largest problem has been seen.
        let mut buf: Vec<f64> = core::mem::replace(&mut ws.a, DMatrix::zeros(0, 0))
            .data
            .into();
        buf.clear();
        buf.resize(m_rows * m_rows, 0.0);
        ws.a = DMatrix::from_vec(m_rows, m_rows, buf);
    }
    // Rows of one robot meet on the common part of their chains, a common tail (two paths
    // to the root share the root's side of their meeting dof); rows of different robots do
    // not couple. Sums run in ascending dof order.
    for (bi, li) in ws.layout.iter().enumerate() {
        for lj in &ws.layout[bi..] {
            // (side of i, side of j, common tail length) for each robot both touch.
            let mut meet = [(Side::default(), Side::default(), 0usize); 2];
            let mut n_meet = 0;
            for si in li.sides() {
                for sj in lj.sides() {
                    if si.robot != sj.robot {
                        continue;
                    }
                    let common = if si.len == 0 || sj.len == 0 {
                        0
                    } else {
                        let r = &w.robots[si.robot];
                        usize::from(r.shared_tail[ws.chain[si.at] * r.model.nv + ws.chain[sj.at]])
                    };
                    meet[n_meet] = (*si, *sj, common);
                    n_meet += 1;
                }
            }
            let mut acc = [[0.0f64; 3]; 3];
            match (li.nrows, lj.nrows) {
                (3, 3) => tail_dots::<3, 3>(&ws.wv, &meet[..n_meet], &mut acc),
                (3, _) => tail_dots::<3, 1>(&ws.wv, &meet[..n_meet], &mut acc),
                (_, 3) => tail_dots::<1, 3>(&ws.wv, &meet[..n_meet], &mut acc),
                _ => tail_dots::<1, 1>(&ws.wv, &meet[..n_meet], &mut acc),
            }
            for ki in 0..li.nrows {
                let i = li.row + ki;
                for kj in 0..lj.nrows {
                    let j = lj.row + kj;
                    if j >= i {
                        ws.a[(i, j)] = acc[ki][kj];
                        ws.a[(j, i)] = acc[ki][kj];
                    }
                }
            }
        }
    }
    for i in 0..m_rows {
        ws.r.push(settings.softness * ws.a[(i, i)] + 1e-10);
    }

    // Stage 5: impulses, warm-started from the previous step's matching contacts.
    ws.lambda.clear();
    ws.lambda.resize(m_rows, 0.0);
    let mut row = 0;
    for b in &ws.blocks {
        match *b {
            Block::Contact(ci) => {
                let key = ws.contacts[ci].key();
                // Contacts mostly come back in the same order: try the same slot first.
                let same = ws.warm.get(ci).filter(|(k, _)| *k == key);
                if let Some((_, l)) = same.or_else(|| ws.warm.iter().find(|(k, _)| *k == key)) {
                    ws.lambda[row..row + 3].copy_from_slice(l);
                }
                row += 3;
            }
            Block::Limit(..) => row += 1,
        }
    }
    let stats = if m_rows > 0 {
        let problem = ContactProblem {
            a: &ws.a,
            r: &ws.r,
            b: &ws.b,
            rows: &ws.rows,
        };
        w.solver.solve_trusted(&problem, &mut ws.lambda)?
    } else {
        SolveStats {
            iterations: 0,
            residual: 0.0,
            status: SolveStatus::Solved,
        }
    };

    // Stage 6: post-impulse velocities and positions.
    let mut failed = None;
    for (ri, r) in w.robots.iter_mut().enumerate() {
        let nv = r.model.nv;
        // v⁺ = v_free + M⁻¹ Jᵀ λ: one full solve of the generalised impulse.
        let x = &mut ws.tmp[..nv];
        x.fill(0.0);
        for l in &ws.layout {
            for sd in l.sides().iter().filter(|sd| sd.robot == ri) {
                let chain = &ws.chain[sd.at..sd.at + sd.len];
                for k in 0..l.nrows {
                    let lk = ws.lambda[l.row + k];
                    if lk != 0.0 {
                        let jrow = &ws.jv[sd.val + k * sd.len..][..sd.len];
                        for (d, jd) in chain.iter().zip(jrow) {
                            x[*d] += jd * lk;
                        }
                    }
                }
            }
        }
        solve_mass_matrix(&r.model, &r.data, x)?;
        for d in 0..nv {
            r.v[d] = ws.v_free[r.offset + d] + x[d];
        }
        let q0 = &ws.q_backup[ri];
        integrate(&r.model, q0, &r.v, dt, &mut r.q)?;
        if failed.is_none() {
            if let Some(i) = r.v.iter().position(|x| !x.is_finite()) {
                failed = Some((ri, "v", i, r.v[i]));
            } else if let Some(i) = r.q.iter().position(|x| !x.is_finite()) {
                failed = Some((ri, "q", i, r.q[i]));
            }
        }
    }
    if let Some((ri, what, index, value)) = failed {
        for (i, r) in w.robots.iter_mut().enumerate() {
            r.q.copy_from_slice(&ws.q_backup[i]);
            r.v.copy_from_slice(&ws.v_backup[i]);
        }
        return Err(BackendError::NonFinite {
            robot: w.robots[ri].name.clone(),
            what,
            index,
            value,
        });
    }

    // Reports and warm-start memory.
    for r in &mut w.robots {
        r.report.clear();
    }
    ws.warm_next.clear();
    let mut row = 0;
    for b in &ws.blocks {
        match *b {
            Block::Contact(ci) => {
                let c = ws.contacts[ci];
                let l = [ws.lambda[row], ws.lambda[row + 1], ws.lambda[row + 2]];
                ws.warm_next.push((c.key(), l));
                let n = c.point.normal;
                let (t1, t2) = ws.tangents[ci];
                let f: Vec3 = (n * l[0] + t1 * l[1] + t2 * l[2]) / dt;
                let ra = &mut w.robots[c.robot];
                let g = &ra.geoms[c.geom];
                let (joint, role) = (g.joint, g.role);
                ra.report.add(joint, role, f);
                if let Other::Robot(rb, gb) = c.other {
                    let robot_b = &mut w.robots[rb];
                    let h = &robot_b.geoms[gb];
                    let (joint, role): (usize, BodyRole) = (h.joint, h.role);
                    robot_b.report.add(joint, role, -f);
                }
                row += 3;
            }
            Block::Limit(..) => row += 1,
        }
    }
    core::mem::swap(&mut ws.warm, &mut ws.warm_next);
    ws.last_dt = dt;
    w.time += dt;
    Ok(StepStats {
        contacts: ws.contacts.len(),
        rows: m_rows,
        solver_iterations: stats.iterations,
        solver_residual: stats.residual,
    })
}

impl Workspace {
    pub(crate) fn problem(&self) -> ContactProblem<'_> {
        ContactProblem {
            a: &self.a,
            r: &self.r,
            b: &self.b,
            rows: &self.rows,
        }
    }

    pub(crate) fn impulses(&self) -> &[f64] {
        &self.lambda
    }

    /// Each contact point of the last step with the force on its "a" robot (as the reports
    /// sum them).
    pub(crate) fn contact_forces(&self) -> Vec<crate::ContactForce> {
        let mut out = Vec::with_capacity(self.contacts.len());
        if self.last_dt <= 0.0 {
            return out;
        }
        let mut row = 0;
        for b in &self.blocks {
            match *b {
                Block::Contact(ci) => {
                    let c = &self.contacts[ci];
                    let l = &self.lambda[row..row + 3];
                    let n = c.point.normal;
                    let (t1, t2) = tangents(&n);
                    out.push(crate::ContactForce {
                        robot: c.robot,
                        other_robot: match c.other {
                            Other::Robot(rb, _) => Some(rb),
                            Other::Static(_) => None,
                        },
                        position: c.point.position,
                        force: (n * l[0] + t1 * l[1] + t2 * l[2]) / self.last_dt,
                    });
                    row += 3;
                }
                Block::Limit(..) => row += 1,
            }
        }
        out
    }
}

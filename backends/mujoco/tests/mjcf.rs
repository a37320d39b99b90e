//! The MJCF generator without libmujoco: well-formed XML, one body per model body, masses
//! and inertias written exactly, joints, motors, contact pairs and filters, bad scenes.

use cojump_core::backend::{Friction, Scene};
use cojump_core::model::{box_inertia, JointKind, ModelBuilder, RootKind, Shape};
use cojump_core::scenes::{default_stance, standing};
use cojump_core::spatial::{Inertia, Se3, Vec3};
use cojump_mujoco::mjcf::{self, GeomRef, MjcfOptions};
use cojump_testkit::robot;
use cojump_testkit::robots::{stack, standing_robot};
use quick_xml::events::Event;
use quick_xml::Reader;

/// One element of the document: name, attributes.
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    depth: usize,
}

impl Element {
    fn get(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
    fn nums(&self, key: &str) -> Vec<f64> {
        self.get(key)
            .unwrap_or_else(|| panic!("<{}> has no {key}", self.name))
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect()
    }
}

/// Parses the document (quick-xml checks that end tags match) into its elements.
fn parse(xml: &str) -> Vec<Element> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().check_end_names = true;
    let mut out = Vec::new();
    let mut depth = 0usize;
    loop {
        let ev = reader.read_event().expect("well-formed XML");
        let (e, empty) = match ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                depth -= 1;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
        let attrs = e
            .attributes()
            .map(|a| {
                let a = a.expect("attribute");
                (
                    String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                    a.unescape_value().expect("attribute value").into_owned(),
                )
            })
            .collect();
        out.push(Element { name, attrs, depth });
        if !empty {
            depth += 1;
        }
    }
    assert_eq!(depth, 0, "unbalanced document");
    out
}

#[test]
fn every_robot_writes_a_well_formed_model_with_its_bodies_masses_and_joints() {
    for name in ["go1", "go2", "aliengo", "js01"] {
        let m = robot(name);
        let scene = standing(m.clone(), &default_stance(name)).unwrap();
        let doc = mjcf::generate(&scene, &MjcfOptions::default()).unwrap();
        let els = parse(&doc.xml);
        assert_eq!(els[0].name, "mujoco");
        let bodies: Vec<_> = els.iter().filter(|e| e.name == "body").collect();
        assert_eq!(bodies.len(), m.njoints() - 1, "{name}: one body per joint");
        assert_eq!(doc.bodies, m.njoints() - 1);
        let inertials: Vec<_> = els.iter().filter(|e| e.name == "inertial").collect();
        let mass: f64 = inertials.iter().map(|e| e.nums("mass")[0]).sum();
        assert_eq!(mass, m.mass(), "{name}: masses are written exactly");
        // Every body's full inertia tensor, exactly.
        for j in 1..m.njoints() {
            let b = &m.bodies[j];
            // The body's own <inertial> is its direct child.
            let pos = els
                .iter()
                .position(|e| e.name == "body" && e.get("name") == Some(&mjcf::body_name(0, j)))
                .unwrap();
            let inertial = els[pos..]
                .iter()
                .find(|e| e.name == "inertial" && e.depth == els[pos].depth + 1)
                .unwrap();
            let fi = inertial.nums("fullinertia");
            let i = &b.inertia.inertia_com;
            assert_eq!(
                fi,
                vec![
                    i[(0, 0)],
                    i[(1, 1)],
                    i[(2, 2)],
                    i[(0, 1)],
                    i[(0, 2)],
                    i[(1, 2)]
                ],
                "{name}: body {j}"
            );
            assert_eq!(inertial.nums("pos"), b.inertia.com.as_slice().to_vec());
        }
        assert_eq!(
            els.iter().filter(|e| e.name == "freejoint").count(),
            1,
            "{name}: one free joint"
        );
        let joints: Vec<_> = els.iter().filter(|e| e.name == "joint").collect();
        assert_eq!(joints.len(), m.nv - 6, "{name}");
        for j in m.joints.iter().skip(2) {
            let idx = m.joint_id(&j.name).unwrap();
            let el = joints
                .iter()
                .find(|e| e.get("name") == Some(&mjcf::joint_name(0, idx)))
                .unwrap();
            assert_eq!(el.get("type"), Some("hinge"));
            assert_eq!(el.nums("axis"), j.axis.as_slice().to_vec());
            assert_eq!(el.nums("armature"), vec![0.01]);
            assert_eq!(el.nums("damping"), vec![j.damping]);
            if j.kind == JointKind::Revolute {
                assert_eq!(el.nums("range"), vec![j.limits.lower, j.limits.upper]);
            }
        }
        // Motors (torque inputs), never position servos.
        let motors: Vec<_> = els.iter().filter(|e| e.name == "motor").collect();
        assert_eq!(motors.len(), 12, "{name}");
        assert_eq!(doc.actuators, 12);
        assert!(!els
            .iter()
            .any(|e| e.name == "position" || e.name == "velocity"));
        // Collision geoms: every one of the model's, plus the ground plane, with no default
        // collision filtering (explicit pairs only).
        let geoms: Vec<_> = els.iter().filter(|e| e.name == "geom").collect();
        assert_eq!(geoms.len(), m.geometries.len() + 1, "{name}");
        assert!(geoms
            .iter()
            .all(|g| g.get("contype") == Some("0") && g.get("conaffinity") == Some("0")));
        assert_eq!(
            geoms
                .iter()
                .filter(|g| g.get("type") == Some("plane"))
                .count(),
            1
        );
        let pairs = els.iter().filter(|e| e.name == "pair").count();
        assert_eq!(
            pairs,
            m.geometries.len(),
            "{name}: each geom against the ground"
        );
        let option = els.iter().find(|e| e.name == "option").unwrap();
        assert_eq!(option.get("integrator"), Some("implicitfast"));
        assert_eq!(option.get("cone"), Some("elliptic"));
        assert_eq!(option.nums("gravity"), vec![0.0, 0.0, -9.81]);
        let compiler = els.iter().find(|e| e.name == "compiler").unwrap();
        assert_eq!(compiler.get("inertiafromgeom"), Some("false"));
        assert_eq!(compiler.get("angle"), Some("radian"));
    }
}

#[test]
fn free_joint_body_starts_at_the_scene_pose() {
    let scene = standing_robot("go1");
    let doc = mjcf::generate(&scene, &MjcfOptions::default()).unwrap();
    let els = parse(&doc.xml);
    let root = els
        .iter()
        .find(|e| e.get("name") == Some(&mjcf::body_name(0, 1)))
        .unwrap();
    assert_eq!(root.nums("pos"), scene.robots[0].q[0..3].to_vec());
    assert_eq!(root.depth, 2, "the base is a child of the world body");
}

#[test]
fn cojump_stack_pairs_follow_the_scene_filters() {
    for (l, j) in [("aliengo", "go1"), ("js01", "go2")] {
        let scene = stack(l, j, 0.0);
        let doc = mjcf::generate(&scene, &MjcfOptions::default()).unwrap();
        let els = parse(&doc.xml);
        let (ml, mj) = (&scene.robots[0].model, &scene.robots[1].model);
        let bodies = els.iter().filter(|e| e.name == "body").count();
        assert_eq!(bodies, ml.njoints() - 1 + mj.njoints() - 1);
        let mass: f64 = els
            .iter()
            .filter(|e| e.name == "inertial")
            .map(|e| e.nums("mass")[0])
            .sum();
        assert!((mass - (ml.mass() + mj.mass())).abs() < 1e-12);
        // The board is a geom of the launcher's trunk body.
        let board = ml
            .geometries
            .iter()
            .position(|g| g.link == "board")
            .unwrap();
        let board_name = mjcf::geom_name(GeomRef::Robot(0, board));
        let pos = els
            .iter()
            .position(|e| e.get("name") == Some(&board_name))
            .unwrap();
        let parent = els[..pos]
            .iter()
            .rev()
            .find(|e| e.name == "body" && e.depth + 1 == els[pos].depth)
            .unwrap();
        assert_eq!(parent.get("name"), Some(mjcf::body_name(0, 1).as_str()));
        // Pairs: every geom of both robots against the ground, and the jumper's geoms
        // against the launcher's board and trunk only.
        let b_geoms = ml
            .geometries
            .iter()
            .filter(|g| g.link == "board" || g.link == ml.bodies[1].name)
            .count();
        assert!(b_geoms >= 2, "{l}: board and trunk shapes");
        let want = ml.geometries.len() + mj.geometries.len() + mj.geometries.len() * b_geoms;
        assert_eq!(doc.pairs.len(), want);
        assert_eq!(els.iter().filter(|e| e.name == "pair").count(), want);
        for p in &doc.pairs {
            if let (GeomRef::Robot(1, _), GeomRef::Robot(0, gb)) = (p.geom2, p.geom1) {
                let link = &ml.geometries[gb].link;
                assert!(link == "board" || *link == ml.bodies[1].name, "{link}");
            }
            assert!(
                !matches!((p.geom1, p.geom2), (GeomRef::Robot(a, _), GeomRef::Robot(b, _)) if a == b)
            );
        }
        assert_eq!(els.iter().filter(|e| e.name == "motor").count(), 24);
    }
}

#[test]
fn statics_and_friction_are_written() {
    let mut scene = stack("aliengo", "go1", 0.0);
    scene.add_box(
        "platform",
        Vec3::new(1.0, 1.0, 0.5),
        Se3::new(
            cojump_core::spatial::exp3(&Vec3::new(0.0, 0.0, 0.3)),
            Vec3::new(2.0, 0.0, 0.25),
        ),
    );
    scene.statics[0].friction = Friction {
        static_mu: 1.0,
        dynamic_mu: 0.9,
    };
    scene.robots[1].params.friction = Friction {
        static_mu: 0.5,
        dynamic_mu: 0.4,
    };
    let doc = mjcf::generate(&scene, &MjcfOptions::default()).unwrap();
    let els = parse(&doc.xml);
    let platform = els.iter().find(|e| e.get("name") == Some("s1")).unwrap();
    assert_eq!(platform.get("type"), Some("box"));
    assert_eq!(platform.nums("size"), vec![0.5, 0.5, 0.25]);
    assert_eq!(platform.nums("pos"), vec![2.0, 0.0, 0.25]);
    let quat = platform.nums("quat");
    assert!((quat[0] - 0.15f64.cos()).abs() < 1e-12 && (quat[3] - 0.15f64.sin()).abs() < 1e-12);
    let pairs: Vec<_> = els.iter().filter(|e| e.name == "pair").collect();
    for (p, el) in doc.pairs.iter().zip(&pairs) {
        assert_eq!(el.get("geom1"), Some(mjcf::geom_name(p.geom1).as_str()));
        let want = match (p.geom1, p.geom2) {
            (GeomRef::Static(0), GeomRef::Robot(1, _)) => 0.75,
            (GeomRef::Static(0), GeomRef::Robot(0, _)) => 0.9,
            (GeomRef::Static(1), GeomRef::Robot(1, _)) => 0.65,
            (GeomRef::Static(1), GeomRef::Robot(0, _)) => 0.8,
            (GeomRef::Robot(0, _), GeomRef::Robot(1, _)) => 0.65,
            other => panic!("unexpected pair {other:?}"),
        };
        let f = el.nums("friction");
        assert!((f[0] - want).abs() < 1e-12 && f[0] == f[1], "{p:?}: {f:?}");
        assert_eq!(el.get("condim"), Some("3"));
    }
}

#[test]
fn all_shapes_and_joint_kinds_are_written() {
    let mut b = ModelBuilder::new(
        "shapes",
        RootKind::FreeFlyer,
        "base",
        Inertia::new(
            1.0,
            Vec3::zeros(),
            box_inertia(1.0, Vec3::new(0.1, 0.1, 0.1)),
        ),
    );
    let link = |m: f64| {
        Inertia::new(
            m,
            Vec3::new(0.0, 0.0, -0.05),
            box_inertia(m, Vec3::new(0.02, 0.02, 0.1)),
        )
    };
    let j1 = b
        .add_joint(
            1,
            "slider",
            JointKind::Prismatic,
            Se3::new(
                cojump_core::spatial::exp3(&Vec3::new(0.2, 0.0, 0.0)),
                Vec3::new(0.1, 0.0, 0.0),
            ),
            Vec3::new(0.0, 0.0, 1.0),
            cojump_core::model::JointLimits {
                lower: -0.1,
                upper: 0.1,
                ..Default::default()
            },
            "slide_link",
            link(0.3),
        )
        .unwrap();
    let j2 = b
        .add_joint(
            j1,
            "wheel",
            JointKind::Continuous,
            Se3::IDENTITY,
            Vec3::new(0.0, 1.0, 1.0),
            Default::default(),
            "wheel_link",
            link(0.2),
        )
        .unwrap();
    b.set_dynamics(j2, 0.3, 0.05).unwrap();
    for (i, (joint, shape)) in [
        (
            1,
            Shape::Box {
                half_extents: Vec3::new(0.05, 0.05, 0.05),
            },
        ),
        (
            j1,
            Shape::Capsule {
                radius: 0.01,
                length: 0.1,
            },
        ),
        (
            j2,
            Shape::Cylinder {
                radius: 0.03,
                length: 0.02,
            },
        ),
        (j2, Shape::Sphere { radius: 0.02 }),
    ]
    .into_iter()
    .enumerate()
    {
        b.add_geometry(&format!("g{i}"), "l", joint, Se3::IDENTITY, shape)
            .unwrap();
    }
    let m = b.build().unwrap();
    let mut scene = Scene::with_ground();
    let mut q = m.neutral();
    q[2] = 0.5;
    scene.add_robot("shapes", m, q);
    let doc = mjcf::generate(&scene, &MjcfOptions::default()).unwrap();
    let els = parse(&doc.xml);
    let geom = |i: usize| {
        els.iter()
            .find(|e| e.get("name") == Some(&mjcf::geom_name(GeomRef::Robot(0, i))))
            .unwrap()
    };
    assert_eq!(geom(0).get("type"), Some("box"));
    assert_eq!(geom(1).get("type"), Some("capsule"));
    assert_eq!(geom(1).nums("size"), vec![0.01, 0.05]);
    assert_eq!(geom(2).get("type"), Some("cylinder"));
    assert_eq!(geom(2).nums("size"), vec![0.03, 0.01]);
    assert_eq!(geom(3).get("type"), Some("sphere"));
    let joint = |n: &str| els.iter().find(|e| e.get("name") == Some(n)).unwrap();
    let slide = joint(&mjcf::joint_name(0, j1));
    assert_eq!(slide.get("type"), Some("slide"));
    assert_eq!(slide.nums("range"), vec![-0.1, 0.1]);
    let wheel = joint(&mjcf::joint_name(0, j2));
    assert_eq!(wheel.get("type"), Some("hinge"));
    assert_eq!(wheel.get("limited"), Some("false"));
    assert_eq!(wheel.nums("damping"), vec![0.3]);
    assert_eq!(wheel.nums("frictionloss"), vec![0.05]);
    let a = wheel.nums("axis");
    assert!((a[1] - 0.5f64.sqrt()).abs() < 1e-15 && (a[2] - 0.5f64.sqrt()).abs() < 1e-15);
    let body = joint(&mjcf::body_name(0, j1));
    assert_eq!(body.nums("pos"), vec![0.1, 0.0, 0.0]);
    let quat = body.nums("quat");
    assert!((quat[0] - 0.1f64.cos()).abs() < 1e-12 && (quat[1] - 0.1f64.sin()).abs() < 1e-12);
}

#[test]
fn disabling_constraints_writes_the_flag() {
    let scene = standing_robot("go1");
    let opts = MjcfOptions {
        disable_constraints: true,
        ..Default::default()
    };
    let els = parse(&mjcf::generate(&scene, &opts).unwrap().xml);
    let flag = els.iter().find(|e| e.name == "flag").unwrap();
    assert_eq!(flag.get("constraint"), Some("disable"));
}

#[test]
fn scenes_mujoco_cannot_express_are_refused_with_the_reason() {
    let mut scene = stack("aliengo", "go1", 0.0);
    scene.robot_pairs[0].b_links = vec!["no_such_link".into()];
    let e = mjcf::generate(&scene, &MjcfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no collision shape") && e.contains("no_such_link"),
        "{e}"
    );
    let mut scene = stack("aliengo", "go1", 0.0);
    scene.robot_pairs[0].b = 1;
    let e = mjcf::generate(&scene, &MjcfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot pair"), "{e}");
    let mut scene = standing_robot("go1");
    scene.robots[0].q[0] = f64::NAN;
    let e = mjcf::generate(&scene, &MjcfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("\"go1\"") && e.contains("finite"), "{e}");
    let mut scene = standing_robot("go1");
    scene.statics[0].friction.static_mu = -1.0;
    let e = mjcf::generate(&scene, &MjcfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("friction"), "{e}");
    let fixed = ModelBuilder::new(
        "fixed",
        RootKind::Fixed,
        "base",
        Inertia::new(
            1.0,
            Vec3::zeros(),
            box_inertia(1.0, Vec3::new(0.1, 0.1, 0.1)),
        ),
    )
    .build()
    .unwrap();
    let mut scene = Scene::with_ground();
    scene.add_robot("arm", fixed, vec![]);
    let e = mjcf::generate(&scene, &MjcfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("floating base"), "{e}");
}

//! Imperfect but common robot files: what loads with a warning (and is then used as given, as
//! Pinocchio does), what `strict` refuses, what `balance_inertia` repairs, fixed bases, mimic
//! joints, meshes and appearance elements urdf-rs alone would refuse. The dynamics of such
//! files are compared with Pinocchio in `tests/pinocchio.rs` (the real-robot corpus).

use cojump_core::model::{balanced_inertia, check_inertia, principal_moments, InertiaIssue};
use cojump_core::spatial::{Inertia, Mat3, Se3, Vec3};
use cojump_core::urdf::UrdfOptions;
use cojump_core::{Model, Shape};
use cojump_testkit::cli::write;
use proptest::prelude::*;

const STRICT: UrdfOptions = UrdfOptions {
    strict: true,
    balance_inertia: false,
    package_dirs: Vec::new(),
};

fn inertial(mass: f64, [ixx, iyy, izz, ixy, ixz, iyz]: [f64; 6]) -> String {
    format!(
        r#"<inertial><mass value="{mass}"/><inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="{ixy}" ixz="{ixz}" iyz="{iyz}"/></inertial>"#
    )
}

/// Why [`STRICT`] loading refuses `xml`.
fn strict_error(xml: &str) -> String {
    Model::from_urdf_str_with(xml, &STRICT)
        .unwrap_err()
        .to_string()
}

const TRUNK: [f64; 6] = [0.02, 0.05, 0.06, 0.0, 0.0, 0.0];

/// A trunk `base` with child link `x` on a joint of `kind` (fixed or revolute about y).
fn robot_with(kind: &str, child_inertial: &str) -> String {
    let limit = if kind == "fixed" {
        ""
    } else {
        r#"<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/>"#
    };
    format!(
        r#"<robot name="r"><link name="base">{}</link><link name="x">{child_inertial}</link>
        <joint name="j" type="{kind}"><parent link="base"/><child link="x"/><origin xyz="0.1 0 0"/>{limit}</joint></robot>"#,
        inertial(5.0, TRUNK)
    )
}

const CAMERA: [f64; 6] = [1.374e-3, 8.672e-6, 6.688e-4, 0.0, 0.0, 0.0];

#[test]
fn a_dummy_root_link_loads_and_strict_refuses_it() {
    // The Unitree / ANYmal pattern: `base` (mass 1e-6, every entry 1e-6: a rank-1 inertia)
    // fixed to the real `trunk`.
    let xml = format!(
        r#"<robot name="r"><link name="base">{}</link><link name="trunk">{}</link>
        <joint name="floating_base" type="fixed"><parent link="base"/><child link="trunk"/></joint></robot>"#,
        inertial(1e-6, [1e-6; 6]),
        inertial(5.0, TRUNK)
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert_eq!(m.nv, 6);
    assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
    let w = &m.warnings[0];
    assert!(
        w.starts_with("link \"base\": inertia violates the triangle inequality")
            && w.contains("used as given"),
        "{w}"
    );
    // Used as given: the body is the exact sum of the two links.
    let sum = Inertia::new(1e-6, Vec3::zeros(), Mat3::from_element(1e-6)).combined(&Inertia::new(
        5.0,
        Vec3::zeros(),
        Mat3::from_diagonal(&Vec3::new(0.02, 0.05, 0.06)),
    ));
    assert!(
        (m.bodies[1].inertia.inertia_com - sum.inertia_com)
            .abs()
            .max()
            < 1e-15
    );
    let e = strict_error(&xml);
    assert!(
        e.starts_with("link \"base\": inertia violates the triangle inequality"),
        "{e}"
    );
}

#[test]
fn round_off_is_never_a_problem() {
    // iCub's export: point masses written with inertia −5.4e-20 (zero) off the frame origin.
    let xml = robot_with(
        "revolute",
        r#"<inertial><mass value="0.526"/><origin xyz="0 0 0.03045"/><inertia ixx="-5.42101e-20" ixy="0" ixz="0" iyy="-5.42101e-20" iyz="0" izz="0"/></inertial>"#,
    );
    for options in [UrdfOptions::default(), STRICT] {
        let m = Model::from_urdf_str_with(&xml, &options).unwrap();
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    }
    // A flat plate (a = b + c exactly) printed with 6 significant digits.
    let plate = robot_with(
        "revolute",
        &inertial(1.0, [0.333333, 0.666667, 0.333333, 0.0, 0.0, 0.0]),
    );
    assert!(Model::from_urdf_str_with(&plate, &STRICT)
        .unwrap()
        .warnings
        .is_empty());
}

#[test]
fn an_impossible_link_inertia_warns_and_is_used_as_given() {
    for kind in ["fixed", "revolute"] {
        let xml = robot_with(kind, &inertial(0.1, CAMERA));
        let m = Model::from_urdf_str(&xml).unwrap();
        assert_eq!(m.warnings.len(), 1, "{kind}: {:?}", m.warnings);
        let w = &m.warnings[0];
        assert!(
            w.starts_with("link \"x\": inertia violates the triangle inequality"),
            "{w}"
        );
        assert!(w.contains("1.374e-3 > 6.688e-4 + 8.672e-6"), "{w}");
        assert!(w.contains("used as given"), "{w}");
        assert_eq!(
            w.contains("merged into the body of link \"base\""),
            kind == "fixed",
            "{w}"
        );
        if kind == "revolute" {
            // Its own body: exactly the file's numbers.
            let got = m.bodies[2].inertia.inertia_com;
            assert_eq!(
                got,
                Mat3::from_diagonal(&Vec3::new(CAMERA[0], CAMERA[1], CAMERA[2]))
            );
        }
        let e = strict_error(&xml);
        assert!(
            e.starts_with("link \"x\": inertia violates the triangle inequality"),
            "{e}"
        );
        assert!(e.contains("strict"), "{e}");
    }
}

#[test]
fn balance_inertia_repairs_as_mujoco_does() {
    let options = UrdfOptions {
        balance_inertia: true,
        ..UrdfOptions::default()
    };
    let m = Model::from_urdf_str_with(&robot_with("revolute", &inertial(0.1, CAMERA)), &options)
        .unwrap();
    let w = &m.warnings[0];
    assert!(
        w.contains("balanced") && w.contains("balance_inertia"),
        "{w}"
    );
    let mean = (CAMERA[0] + CAMERA[1] + CAMERA[2]) / 3.0;
    let got = m.bodies[2].inertia.inertia_com;
    assert!((got - Mat3::identity() * mean).abs().max() < 1e-18, "{got}");
    assert_eq!(m.bodies[2].inertia.mass, 0.1);
    // A valid inertia is left alone.
    let ok = Model::from_urdf_str_with(&robot_with("revolute", &inertial(1.0, TRUNK)), &options)
        .unwrap();
    assert!(ok.warnings.is_empty());
    assert_eq!(
        ok.bodies[2].inertia.inertia_com,
        Mat3::from_diagonal(&Vec3::new(0.02, 0.05, 0.06))
    );
}

#[test]
fn massless_links_keep_their_rotational_inertia() {
    // Bolt's feet: mass 0, inertia 1e-4 on a fixed joint.
    let foot = [1e-4, 2e-4, 3e-4, 0.0, 0.0, 0.0];
    let m = Model::from_urdf_str(&robot_with("fixed", &inertial(0.0, foot))).unwrap();
    assert_eq!(m.warnings.len(), 1);
    assert!(
        m.warnings[0].starts_with("link \"x\": massless body with non-zero inertia"),
        "{}",
        m.warnings[0]
    );
    let want = Mat3::from_diagonal(&Vec3::new(0.02 + 1e-4, 0.05 + 2e-4, 0.06 + 3e-4));
    assert!((m.bodies[1].inertia.inertia_com - want).abs().max() < 1e-15);
    assert!(
        Model::from_urdf_str_with(&robot_with("fixed", &inertial(0.0, foot)), &STRICT).is_err()
    );
    // On a prismatic joint alone it moves nothing: the mass matrix would be singular.
    let slider = robot_with("revolute", &inertial(0.0, foot)).replace("revolute", "prismatic");
    let e = Model::from_urdf_str(&slider).unwrap_err().to_string();
    assert!(e.contains("joint \"j\": moves no mass"), "{e}");
}

#[test]
fn a_body_that_is_not_positive_semi_definite_is_refused() {
    // Alone on its joint, a negative principal moment is what the dynamics would use.
    let bad = [0.01, 0.01, 0.01, 0.02, 0.0, 0.0];
    let e = Model::from_urdf_str(&robot_with("revolute", &inertial(1.0, bad)))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("link \"x\": inertia is not positive semi-definite")
            && e.contains("joint \"j\""),
        "{e}"
    );
    // Merged into a heavy trunk, the body is fine: a warning only (TIAGo's antenna).
    let antenna = [9.0e-8, 0.0, 0.0, 6.0e-8, 0.0, 0.0];
    let m = Model::from_urdf_str(&robot_with("fixed", &inertial(0.01, antenna))).unwrap();
    assert!(m.warnings[0].starts_with("link \"x\": inertia is not positive semi-definite"));
    // balance_inertia repairs the link, so the lone body loads too.
    let options = UrdfOptions {
        balance_inertia: true,
        ..UrdfOptions::default()
    };
    Model::from_urdf_str_with(&robot_with("revolute", &inertial(1.0, bad)), &options).unwrap();
}

#[test]
fn mimic_joints_load_as_independent_joints_or_are_refused_strictly() {
    let xml = format!(
        r#"<robot name="g"><link name="palm">{p}</link><link name="a">{f}</link><link name="b">{f}</link>
        <joint name="f1" type="prismatic"><parent link="palm"/><child link="a"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
        <joint name="f2" type="prismatic"><parent link="palm"/><child link="b"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/><mimic joint="f1" multiplier="1" offset="0"/></joint></robot>"#,
        p = inertial(0.5, TRUNK),
        f = inertial(0.01, [1e-6, 1e-6, 1e-6, 0.0, 0.0, 0.0])
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert_eq!(m.nv, 8, "f2 keeps its own dof");
    assert_eq!(m.warnings.len(), 1);
    assert!(
        m.warnings[0].starts_with("joint \"f2\": mimics joint \"f1\" (multiplier 1, offset 0)"),
        "{}",
        m.warnings[0]
    );
    let e = strict_error(&xml);
    assert!(e.starts_with("joint \"f2\": mimics joint \"f1\""), "{e}");
}

#[test]
fn a_world_root_link_is_a_fixed_base() {
    let xml = format!(
        r#"<robot name="arm"><link name="world"/><link name="base_link">{b}</link><link name="l1">{l}</link>
        <joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/><origin xyz="0 0 0.5"/></joint>
        <joint name="shoulder" type="continuous"><parent link="base_link"/><child link="l1"/><axis xyz="0 0 1"/><limit effort="10" velocity="3"/></joint></robot>"#,
        b = inertial(4.0, TRUNK),
        l = r#"<inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert!(!m.is_floating());
    assert_eq!((m.nq, m.nv), (1, 1));
    assert_eq!(m.actuated_joint_names(), ["shoulder"]);
    // The base welded to the world moves nothing; only the arm link counts.
    assert_eq!(m.mass(), 1.0);
    let f = m.frame_id("base_link").unwrap();
    assert_eq!(m.frames[f].parent_joint, 0);
    assert_eq!(m.joints[1].placement.translation, Vec3::new(0.0, 0.0, 0.5));
    // Any other root floats.
    let floating = Model::from_urdf_str(&xml.replace("world", "mount")).unwrap();
    assert!(floating.is_floating());
    assert_eq!(floating.nv, 7);
}

#[test]
fn visuals_and_materials_are_ignored_even_where_urdf_rs_would_refuse_them() {
    // An empty <texture/> (iCub, Romeo exports).
    let xml = format!(
        r#"<robot name="r"><material name="m"><texture/></material><link name="base">{}
        <visual><geometry><mesh filename="package://x/a.dae"/></geometry><material name="metal"><texture /></material></visual></link></robot>"#,
        inertial(1.0, TRUNK)
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    assert_eq!(m.mass(), 1.0);
}

fn scratch(name: &str) -> std::path::PathBuf {
    cojump_testkit::cli::scratch("urdf", name)
}

/// A binary STL of the 8 corners of the box [lo, hi] (as 12 triangles' worth of vertices).
fn binary_stl(lo: [f32; 3], hi: [f32; 3]) -> Vec<u8> {
    let corners: Vec<[f32; 3]> = (0..8)
        .map(|k| [0, 1, 2].map(|a| if k >> a & 1 == 1 { hi[a] } else { lo[a] }))
        .collect();
    let tris: Vec<[[f32; 3]; 3]> = (0..8)
        .map(|k| [corners[k], corners[(k + 1) % 8], corners[(k + 3) % 8]])
        .collect();
    let mut b = vec![0u8; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for t in &tris {
        b.extend([0u8; 12]);
        for v in t {
            for x in v {
                b.extend(x.to_le_bytes());
            }
        }
        b.extend([0u8; 2]);
    }
    b
}

#[test]
fn mesh_collisions_become_their_bounding_box_when_the_file_is_there() {
    // A ROS-style package: pkg/urdf/r.urdf with package://pkg/meshes/... paths.
    let dir = scratch("mesh");
    let pkg = dir.join("pkg");
    write(
        pkg.join("meshes/foot.stl"),
        binary_stl([-0.01, -0.02, -0.03], [0.03, 0.02, 0.01]),
    );
    write(
        pkg.join("meshes/shin.obj"),
        "# obj\nv 0 0 0\nv 0.1 0.2 0.4\nvn 0 0 1\nv 0.05 -0.2 0.1\nf 1 2 3\n",
    );
    write(
        pkg.join("meshes/plate.stl"),
        "solid p\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid p\n",
    );
    let xml = format!(
        r#"<robot name="r"><link name="base">{}
        <collision name="foot"><origin xyz="1 0 0"/><geometry><mesh filename="package://pkg/meshes/foot.stl" scale="2 1 1"/></geometry></collision>
        <collision name="shin"><geometry><mesh filename="../meshes/shin.obj"/></geometry></collision>
        <collision name="plate"><geometry><mesh filename="package://pkg/meshes/plate.stl"/></geometry></collision>
        <collision name="gone"><geometry><mesh filename="package://pkg/meshes/gone.stl"/></geometry></collision>
        <collision name="dae"><geometry><mesh filename="package://other/x.dae"/></geometry></collision></link></robot>"#,
        inertial(1.0, TRUNK)
    );
    let urdf = pkg.join("urdf/r.urdf");
    write(&urdf, &xml);
    let m = Model::from_urdf_file(&urdf).unwrap();
    let geom = |n: &str| m.geometries.iter().find(|g| g.name == n);
    let close = |a: Vec3, b: Vec3| (a - b).norm() < 1e-6;
    let foot = geom("foot").expect("foot box");
    match foot.shape {
        // x scaled by 2: [-0.02, 0.06] → half 0.04, centre 0.02 (+ the origin's 1).
        Shape::Box { half_extents } => assert!(
            close(half_extents, Vec3::new(0.04, 0.02, 0.02)),
            "{half_extents}"
        ),
        other => panic!("{other:?}"),
    }
    assert!(close(
        foot.placement.translation,
        Vec3::new(1.02, 0.0, -0.01)
    ));
    let shin = geom("shin").expect("shin box (relative path)");
    assert!(
        matches!(shin.shape, Shape::Box { half_extents } if close(half_extents, Vec3::new(0.05, 0.2, 0.2)))
    );
    assert!(close(shin.placement.translation, Vec3::new(0.05, 0.0, 0.2)));
    assert!(geom("plate").is_none() && geom("gone").is_none() && geom("dae").is_none());
    let warned = |n: &str, what: &str| {
        assert!(
            m.warnings.iter().any(|w| w
                .starts_with(&format!("collision \"{n}\" of link \"base\" is a mesh"))
                && w.contains(what)),
            "{n}: {what} in {:#?}",
            m.warnings
        )
    };
    warned("foot", "replaced by its bounding box");
    warned("shin", "replaced by its bounding box");
    warned("plate", "the mesh is flat");
    warned("gone", "skipped (file not found)");
    warned("dae", "skipped (file not found)");
    // Found through package_dirs when the file is read from elsewhere, and the format is named.
    write(dir.join("other/x.dae"), "<COLLADA/>");
    let options = UrdfOptions {
        package_dirs: vec![dir.clone()],
        ..UrdfOptions::default()
    };
    let m = Model::from_urdf_str_with(&xml, &options).unwrap();
    assert!(m.geometries.iter().any(|g| g.name == "foot"));
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("x.dae): skipped") && w.contains(".dae format is not read")),
        "{:#?}",
        m.warnings
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn rotation(r: [f64; 3]) -> Mat3 {
    Se3::from_xyz_rpy([0.0; 3], r).rotation
}

proptest! {
    /// Every real mass distribution passes, however it is rotated, shifted and merged: the
    /// checks flag physics, not round-off.
    #[test]
    fn real_mass_distributions_pass_the_strictest_check(
        parts in prop::collection::vec(
            (1e-4f64..10.0, prop::array::uniform3(-0.5f64..0.5), prop::array::uniform3(1e-3f64..0.5), prop::array::uniform3(-3.0f64..3.0)),
            1..5,
        ),
        point in prop::array::uniform3(-0.5f64..0.5),
    ) {
        let mut total = Inertia::point(1e-3, Vec3::from(point));
        for (m, c, size, rpy) in parts {
            let r = rotation(rpy);
            let boxed = cojump_core::model::box_inertia(m, Vec3::from(size));
            total = total.combined(&Inertia::new(m, Vec3::from(c), r * boxed * r.transpose()));
            prop_assert_eq!(check_inertia("b", &total).unwrap(), None);
        }
    }

    /// Merging adds spatial inertias about the common origin, massless parts included.
    #[test]
    fn merging_adds_spatial_inertias(
        m1 in 0.0f64..5.0, m2 in prop_oneof![Just(0.0), 0.0f64..5.0],
        c1 in prop::array::uniform3(-1.0f64..1.0), c2 in prop::array::uniform3(-1.0f64..1.0),
        d1 in prop::array::uniform3(0.0f64..0.1), d2 in prop::array::uniform3(0.0f64..0.1),
    ) {
        let a = Inertia::new(m1, Vec3::from(c1), Mat3::from_diagonal(&Vec3::from(d1)));
        let b = Inertia::new(m2, Vec3::from(c2), Mat3::from_diagonal(&Vec3::from(d2)));
        let (sa, sb, sum) = (a.to_spatial(), b.to_spatial(), a.combined(&b).to_spatial());
        prop_assert!((sum.mass - sa.mass - sb.mass).abs() < 1e-12);
        prop_assert!((sum.h - sa.h - sb.h).norm() < 1e-12);
        prop_assert!((sum.inertia_origin - sa.inertia_origin - sb.inertia_origin).abs().max() < 1e-12);
    }

    /// The balanced inertia keeps mass, centre and trace, and is physical.
    #[test]
    fn balanced_inertias_are_physical(
        d in prop::array::uniform3(-0.01f64..1.0), rpy in prop::array::uniform3(-3.0f64..3.0), mass in 0.01f64..10.0,
    ) {
        let r = rotation(rpy);
        let i = Inertia::new(mass, Vec3::new(0.1, 0.0, 0.0), r * Mat3::from_diagonal(&Vec3::from(d)) * r.transpose());
        let issue = check_inertia("i", &i).unwrap();
        match balanced_inertia(&i) {
            Some(b) => {
                let repairable = matches!(
                    issue,
                    Some(InertiaIssue::TriangleInequality { .. } | InertiaIssue::NotPositiveSemiDefinite { .. })
                );
                prop_assert!(repairable, "{:?}", issue);
                prop_assert_eq!(b.mass, mass);
                prop_assert!((b.inertia_com.trace() - i.inertia_com.trace()).abs() < 1e-12);
                prop_assert_eq!(check_inertia("b", &b).unwrap(), None);
            }
            None => {
                let [a, b, c] = principal_moments(&i.inertia_com);
                prop_assert!(issue.is_none() || a + b + c <= 0.0, "{:?}", issue);
            }
        }
    }
}

#[test]
fn a_robot_welded_to_the_world_has_no_dofs_and_the_algorithms_cope() {
    let xml = format!(
        r#"<robot name="statue"><link name="world"/><link name="plinth">{}</link>
        <joint name="weld" type="fixed"><parent link="world"/><child link="plinth"/></joint></robot>"#,
        inertial(10.0, TRUNK)
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert_eq!((m.nq, m.nv, m.mass()), (0, 0, 0.0));
    let mut d = cojump_core::Data::new(&m);
    assert!(cojump_core::aba::aba(&m, &mut d, &[], &[], &[], None)
        .unwrap()
        .is_empty());
    assert_eq!(cojump_core::crba::crba(&m, &mut d, &[]).unwrap().nrows(), 0);
    assert!(cojump_core::rnea::nonlinear_effects(&m, &mut d, &[], &[])
        .unwrap()
        .is_empty());
    let _ = cojump_core::energy::center_of_mass(&m, &mut d, &[]);
    assert!(cojump_core::LegMap::new(&m).is_err());
}

//! DH ↔ URDF equivalence, for random arms: a standard DH table and the URDF written from it
//! (joint origins `post(i−1) · pre(i)`, inertials moved by `post(i)`) give the same mass
//! matrix and gravity vector through the numeric reference at random configurations.

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use symdyn_model::{Embedded, Model, load_robot_file_from, numeric};

#[derive(Debug, Clone)]
struct Link {
    prismatic: bool,
    a: f64,
    d: f64,
    alpha: f64,
    theta: f64,
    mass: f64,
    com: [f64; 3],
    /// Principal moments (a valid inertia) and the rotation of its principal axes.
    moments: [f64; 3],
    axes: [f64; 3],
}

fn link() -> impl Strategy<Value = Link> {
    (
        prop::bool::weighted(0.25),
        (-0.5..0.5f64, -0.5..0.5f64, -3.1..3.1f64, -3.1..3.1f64),
        (0.1..5.0f64, [-0.2..0.2f64, -0.2..0.2f64, -0.2..0.2f64]),
        (
            [0.01..0.1f64, 0.01..0.1f64],
            [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64],
        ),
    )
        .prop_map(
            |(prismatic, (a, d, alpha, theta), (mass, com), ([i1, i2], axes))| Link {
                prismatic,
                a,
                d,
                alpha,
                theta,
                mass,
                com,
                // i3 between |i1 − i2| and i1 + i2 keeps the triangle inequality.
                moments: [i1, i2, 0.5 * ((i1 - i2).abs() + i1 + i2)],
                axes,
            },
        )
}

impl Link {
    fn inertia(&self) -> Matrix3<f64> {
        let r = Rotation3::from_euler_angles(self.axes[0], self.axes[1], self.axes[2]);
        let d = Matrix3::from_diagonal(&Vector3::from(self.moments));
        r.matrix() * d * r.matrix().transpose()
    }
    /// The part of the DH transform before the joint motion.
    fn pre(&self) -> (Matrix3<f64>, Vector3<f64>) {
        let rz = *Rotation3::from_axis_angle(&Vector3::z_axis(), self.theta).matrix();
        let t = if self.prismatic {
            Vector3::new(0.0, 0.0, self.d)
        } else {
            Vector3::zeros()
        };
        (rz, t)
    }
    /// The part after it: Tz(d) (revolute only) Tx(a) Rx(α).
    fn post(&self) -> (Matrix3<f64>, Vector3<f64>) {
        let rx = *Rotation3::from_axis_angle(&Vector3::x_axis(), self.alpha).matrix();
        let dz = if self.prismatic { 0.0 } else { self.d };
        (rx, Vector3::new(self.a, 0.0, dz))
    }
}

fn compose(
    (r1, t1): (Matrix3<f64>, Vector3<f64>),
    (r2, t2): (Matrix3<f64>, Vector3<f64>),
) -> (Matrix3<f64>, Vector3<f64>) {
    (r1 * r2, t1 + r1 * t2)
}

/// URDF's fixed-axis roll, pitch, yaw of R = Rz(y) Ry(p) Rx(r).
fn rpy(r: &Matrix3<f64>) -> [f64; 3] {
    let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(*r).euler_angles();
    [roll, pitch, yaw]
}

fn dh_file(links: &[Link]) -> String {
    let mut s =
        String::from("name = \"arm\"\nconvention = \"standard\"\ngravity = [0.3, -0.2, -9.81]\n");
    for (i, l) in links.iter().enumerate() {
        let i3 = l.inertia();
        s += &format!(
            "[[link]]\njoint = \"j{i}\"\ntype = \"{}\"\na = {:?}\nd = {:?}\nalpha = {:?}\ntheta_offset = {:?}\n\
             mass = {:?}\ncom = {:?}\ninertia = [{:?}, {:?}, {:?}]\n\
             limits = {{ position = [-1.0, 1.0], velocity = 1.0, effort = 1.0 }}\n",
            if l.prismatic { "prismatic" } else { "revolute" },
            l.a,
            l.d,
            l.alpha,
            l.theta,
            l.mass,
            l.com,
            [i3[(0, 0)], i3[(0, 1)], i3[(0, 2)]],
            [i3[(1, 0)], i3[(1, 1)], i3[(1, 2)]],
            [i3[(2, 0)], i3[(2, 1)], i3[(2, 2)]],
        );
    }
    s
}

fn urdf(links: &[Link]) -> String {
    let mut s = String::from("<robot name=\"arm\">\n<link name=\"l0\"/>\n");
    let mut before = (Matrix3::identity(), Vector3::zeros());
    for (i, l) in links.iter().enumerate() {
        let (r, t) = compose(before, l.pre());
        let [ro, pi, ya] = rpy(&r);
        let (pr, pt) = l.post();
        let com = pt + pr * Vector3::from(l.com);
        let [cr, cp, cy] = rpy(&pr);
        let i3 = l.inertia();
        s += &format!(
            "<link name=\"l{}\"><inertial><origin xyz=\"{:?} {:?} {:?}\" rpy=\"{cr:?} {cp:?} {cy:?}\"/>\
             <mass value=\"{:?}\"/><inertia ixx=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyy=\"{:?}\" iyz=\"{:?}\" izz=\"{:?}\"/>\
             </inertial></link>\n",
            i + 1,
            com[0],
            com[1],
            com[2],
            l.mass,
            i3[(0, 0)],
            i3[(0, 1)],
            i3[(0, 2)],
            i3[(1, 1)],
            i3[(1, 2)],
            i3[(2, 2)],
        );
        s += &format!(
            "<joint name=\"j{i}\" type=\"{}\"><parent link=\"l{i}\"/><child link=\"l{}\"/>\
             <origin xyz=\"{:?} {:?} {:?}\" rpy=\"{ro:?} {pi:?} {ya:?}\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n",
            if l.prismatic { "prismatic" } else { "revolute" },
            i + 1,
            t[0],
            t[1],
            t[2],
        );
        before = l.post();
    }
    s + "</robot>\n"
}

fn load(files: &[(&str, &str)], main: &str) -> Model {
    load_robot_file_from(main.as_ref(), &Embedded(files)).unwrap_or_else(|e| panic!("{e}"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn dh_tables_and_their_urdfs_have_the_same_dynamics(
        links in prop::collection::vec(link(), 1..6),
        qs in prop::collection::vec(-1.0..1.0f64, 12),
    ) {
        let n = links.len();
        let dh = dh_file(&links);
        let ur = urdf(&links);
        let pointer = format!("name = \"arm\"\nurdf = \"arm.urdf\"\nbase_link = \"l0\"\ntip_link = \"l{n}\"\ngravity = [0.3, -0.2, -9.81]\n");
        let files = [("arm.toml", dh.as_str()), ("arm_urdf.toml", pointer.as_str()), ("arm.urdf", ur.as_str())];
        let (a, b) = (load(&files, "arm.toml"), load(&files, "arm_urdf.toml"));
        let (mut wa, mut wb) = (numeric::Workspace::new(&a), numeric::Workspace::new(&b));
        for q in qs.chunks(n).take(2) {
            let q: Vec<f64> = (0..n).map(|i| q.get(i).copied().unwrap_or(0.3)).collect();
            let (mut ma, mut mb) = (vec![0.0; n * n], vec![0.0; n * n]);
            let (mut ga, mut gb) = (vec![0.0; n], vec![0.0; n]);
            numeric::mass_matrix(&a, &mut wa, &q, &mut ma).unwrap();
            numeric::mass_matrix(&b, &mut wb, &q, &mut mb).unwrap();
            numeric::gravity(&a, &mut wa, &q, &mut ga).unwrap();
            numeric::gravity(&b, &mut wb, &q, &mut gb).unwrap();
            let scale = ma.iter().chain(&ga).fold(1.0f64, |m, x| m.max(x.abs()));
            for (x, y) in ma.iter().zip(&mb).chain(ga.iter().zip(&gb)) {
                prop_assert!((x - y).abs() <= 1e-10 * scale, "DH {x} vs URDF {y}\n{dh}\n{ur}");
            }
        }
    }
}

//! Bad input to `identify`: typed errors naming the data set, sample and field.

use crate::support::*;
use symdyn_identify::DataSet;
use symdyn_identify::{BaseRegressor, IdentifyError, Options, Sample, identify};
use symdyn_identify::{DataError, Field};
use symdyn_runtime::JointLimits;
use symdyn_test_support::Rng;

fn data(count: usize) -> Vec<Sample> {
    let robot = Planar2R::example();
    let truth = Truth {
        base: robot.base_values(),
        viscous: vec![0.0; 2],
        coulomb: vec![0.0; 2],
    };
    let mut rng = Rng::new(5);
    torques(
        &robot,
        &truth,
        random_states(2, count, &mut rng),
        0.0,
        &mut rng,
    )
}

fn err(train: &[Sample], validate: &[Sample]) -> IdentifyError {
    identify(
        &Planar2R::example(),
        train,
        validate,
        &Options::default(),
        &mut |_| {},
    )
    .unwrap_err()
}

#[test]
fn empty_training_data() {
    assert_eq!(err(&[], &data(3)), IdentifyError::NoTrainingSamples);
}

#[test]
fn wrong_length_names_set_sample_and_field() {
    let mut v = data(10);
    v[4].qdd.push(1.0);
    let e = err(&data(20), &v);
    assert_eq!(
        e,
        IdentifyError::Data {
            set: DataSet::Validate,
            source: DataError::Length {
                index: 4,
                field: Field::Qdd,
                expected: 2,
                found: 3
            }
        }
    );
    assert_eq!(
        e.to_string(),
        // Index 4 is the fifth sample: messages count from 1.
        "validation data: sample 5: `qdd` has 3 numbers, expected 2 (one per joint)"
    );
}

#[test]
fn nan_names_set_sample_field_and_joint() {
    let mut t = data(10);
    t[7].tau[1] = f64::NAN;
    let e = err(&t, &[]);
    assert!(matches!(
        e,
        IdentifyError::Data {
            set: DataSet::Train,
            source: DataError::NotFinite {
                index: 7,
                field: Field::Tau,
                element: 1,
                ..
            }
        }
    ));
    assert_eq!(
        e.to_string(),
        // The eighth sample's second torque, named as its CSV column.
        "training data: sample 8: `tau2` is NaN, expected a finite number"
    );
}

/// A regressor that is not finite beyond |q| > 10 (a robot with a singular expression).
struct Blows(Planar2R);
impl BaseRegressor for Blows {
    fn dof(&self) -> usize {
        2
    }
    fn base_count(&self) -> usize {
        6
    }
    fn base_name(&self, k: usize) -> String {
        self.0.base_name(k)
    }
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        self.0.base_regressor(q, qd, qdd, out);
        if q[0].abs() > 10.0 {
            out[3] = f64::INFINITY;
        }
    }
    fn parameters(&self) -> &[f64] {
        self.0.parameters()
    }
    fn base_map(&self) -> &[f64] {
        if self.0.l1 < 0.0 {
            &[]
        } else {
            self.0.base_map()
        }
    }
    fn limits(&self) -> &[JointLimits] {
        self.0.limits()
    }
}

#[test]
fn a_regressor_that_is_not_finite_names_the_sample() {
    let mut t = data(1000);
    t[777].q[0] = 11.0;
    let e = identify(
        &Blows(Planar2R::example()),
        &t,
        &[],
        &Options::default(),
        &mut |_| {},
    )
    .unwrap_err();
    assert_eq!(
        e,
        IdentifyError::RegressorNotFinite {
            set: DataSet::Train,
            index: 777
        }
    );
}

#[test]
fn a_robot_with_a_base_map_of_the_wrong_size() {
    let mut r = Planar2R::example();
    r.l1 = -1.0;
    let e = identify(&Blows(r), &data(10), &[], &Options::default(), &mut |_| {}).unwrap_err();
    assert_eq!(
        e,
        IdentifyError::RobotShape {
            what: "base map",
            expected: 120,
            found: 0
        }
    );
}

#[test]
fn too_few_samples_warn_that_std_devs_are_undefined() {
    // 3 samples × 2 joints = 6 equations for 6 unknowns.
    let id = identify(
        &Planar2R::example(),
        &data(3),
        &[],
        &Options::default(),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(id.sigma, None);
    assert!(id.base_parameters.iter().all(|p| p.std_dev.is_none()));
    assert!(id.warnings.iter().any(|w| matches!(
        w,
        symdyn_identify::Warning::NoResidualDegreesOfFreedom {
            equations: 6,
            rank: 6
        }
    )));
}

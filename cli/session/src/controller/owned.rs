//! A typed controller that owns what it borrows: the arm, the task and the arm's model as the
//! controller sees it (gravity compensated by the robot or not), kept on the heap for the
//! controller's life.

use std::mem::ManuallyDrop;

use symdyn_controller::plant::GravityCompensated;
use symdyn_controller::{Controller, ControllerConfig, QuinticTrajectory};
use symdyn_generated::Robot;

use super::{CommandOut, Stepper};
use crate::Error;

/// What the controller borrows.
struct Parts<const N: usize, R> {
    robot: R,
    task: QuinticTrajectory<N>,
}

/// The model the controller sees: `R` with its gravity compensated by the robot when the
/// settings say so (as `symdyn_controller::simulate` builds it).
type Model<'a, R> = GravityCompensated<'a, R>;

/// The typed controller, borrowing the model and the task.
type Typed<const N: usize, R> = Controller<'static, N, Model<'static, R>, QuinticTrajectory<N>>;

/// A [`Controller`] with its borrows owned. The controller's `'static` references point into
/// two leaked boxes that this value frees only after the controller is dropped, and that it
/// never moves or hands out: the references never outlive what they point to. (Being plain
/// shared references, they make `Owned` `Send` and `Sync` exactly when the parts are `Sync`.)
pub(super) struct Owned<const N: usize, R: Robot<N> + 'static> {
    controller: ManuallyDrop<Typed<N, R>>,
    model: Leaked<Model<'static, R>>,
    parts: Leaked<Parts<N, R>>,
}

/// A box given up for the life of an [`Owned`]: the pointer `Box::into_raw` returned, from
/// which the `'static` shared references are derived and through which it is freed.
struct Leaked<T>(std::ptr::NonNull<T>);

// SAFETY: a `Leaked<T>` is only ever read through shared references (as a `&T`), so it may
// cross and be shared between threads exactly when `&T` may.
unsafe impl<T: Sync> Send for Leaked<T> {}
// SAFETY: as above.
unsafe impl<T: Sync> Sync for Leaked<T> {}

impl<T> Leaked<T> {
    fn new(value: T) -> Self {
        Leaked(std::ptr::NonNull::from(Box::leak(Box::new(value))))
    }

    /// The value, for as long as the box is not freed.
    fn get(&self) -> &'static T {
        // SAFETY: the box is freed only by `free`, after every reference from here is dead.
        unsafe { self.0.as_ref() }
    }

    /// Frees the box.
    ///
    /// # Safety
    /// Once, and only when no reference from [`Leaked::get`] is used any more.
    unsafe fn free(&self) {
        // SAFETY: the caller's contract; the pointer came from `Box::leak`.
        unsafe { drop(Box::from_raw(self.0.as_ptr())) }
    }
}

impl<const N: usize, R: Robot<N> + 'static> Owned<N, R> {
    /// The controller of `config` for `robot` tracking `task`, from the task's pose at t = 0.
    pub(super) fn new(
        robot: R,
        task: QuinticTrajectory<N>,
        config: ControllerConfig<N>,
    ) -> Result<Self, Error> {
        use symdyn_controller::Trajectory;
        // Freed in `Drop` (or below on error), after everything borrowing them.
        let parts = Leaked::new(Parts { robot, task });
        let compensate = config.initial_input.plant_compensates_gravity();
        let model = Leaked::new(GravityCompensated::new(&parts.get().robot, compensate));
        let q0 = parts.get().task.sample(0.0).q;
        match Controller::new(model.get(), &parts.get().task, config, &q0) {
            Ok(c) => Ok(Owned {
                controller: ManuallyDrop::new(c),
                model,
                parts,
            }),
            Err(e) => {
                // SAFETY: nothing borrows the boxes any more (the controller was not made); the
                // model borrows the parts, so it goes first.
                unsafe {
                    model.free();
                    parts.free();
                }
                Err(e.into())
            }
        }
    }

    /// The torque over [−D, 0).
    pub(super) fn initial_torque(&self) -> [f64; N] {
        self.controller.initial_torque()
    }
}

impl<const N: usize, R: Robot<N> + 'static> Drop for Owned<N, R> {
    fn drop(&mut self) {
        // SAFETY: the controller goes first and is never used again; then nothing borrows the
        // boxes, which were leaked in `new` and are freed exactly once, here.
        unsafe {
            ManuallyDrop::drop(&mut self.controller);
            self.model.free();
            self.parts.free();
        }
    }
}

/// `v` as an array of N (the caller checked the length).
fn array<const N: usize>(v: &[f64]) -> &[f64; N] {
    v.try_into()
        .expect("the length was checked by StepController")
}

impl<const N: usize, R: Robot<N> + Send + Sync + 'static> Stepper for Owned<N, R> {
    fn command(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        effort: Option<&[f64]>,
        out: &mut CommandOut,
    ) {
        let c = self
            .controller
            .command_with_effort(t, array(q), array(qd), effort.map(array));
        out.tau.copy_from_slice(&c.tau);
        out.start.0.copy_from_slice(&c.start.0);
        out.start.1.copy_from_slice(&c.start.1);
        out.end.0.copy_from_slice(&c.end.0);
        out.end.1.copy_from_slice(&c.end.1);
    }

    fn prediction(&self, q: &mut [f64], qd: &mut [f64]) {
        let (pq, pqd) = self.controller.prediction();
        q.copy_from_slice(&pq);
        qd.copy_from_slice(&pqd);
    }

    fn reset(&mut self) {
        self.controller.reset();
    }
}

//! The three ways a body moves, behind one trait: sliding along a bed (one degree of freedom
//! with Coulomb friction), a prescribed law s(t), and free rigid motion (Newton-Euler). Each
//! turns the fluid's load into accelerations and advances the body's state by the
//! kick-drift-kick of the fluid (see the module doc of `bodies`).

use super::BodyState;
use crate::motion::SlideLaw;
use crate::scene::{BodyMotion, PrescribedLaw};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::fmt;

/// The constants of a body a motion needs.
#[derive(Clone, Copy, Debug)]
pub struct Inertia<'a> {
    /// Mass (kg; kg/m in 2D).
    pub mass: f64,
    /// Inertia tensor about the centre of mass in the body frame (kg m2).
    pub tensor: &'a Matrix3<f64>,
    /// A 2D body: it turns about the third axis only.
    pub planar: bool,
}

impl Inertia<'_> {
    /// The world-frame inertia I = R I_body R^T for the orientation `rotation`.
    fn world(&self, rotation: &Matrix3<f64>) -> Matrix3<f64> {
        rotation * self.tensor * rotation.transpose()
    }

    /// Angular acceleration for the moment `rhs` (N m; for an impulse, N m s and the result
    /// is a change of angular velocity) with the world-frame inertia `i_world`.
    fn angular(&self, i_world: &Matrix3<f64>, rhs: Vector3<f64>) -> Vector3<f64> {
        if self.planar {
            let izz = i_world[(2, 2)];
            Vector3::new(0.0, 0.0, if izz > 0.0 { rhs.z / izz } else { 0.0 })
        } else {
            i_world
                .try_inverse()
                .map_or(Vector3::zeros(), |inv| inv * rhs)
        }
    }
}

/// The load on a body at one force evaluation.
#[derive(Clone, Copy, Debug)]
pub struct Load {
    /// Force of the fluid (N; N/m in 2D).
    pub force: Vector3<f64>,
    /// Torque of the fluid about the centre of mass (N m).
    pub torque: Vector3<f64>,
    /// Gravity (m/s2).
    pub gravity: Vector3<f64>,
}

/// How a body moves. The body calls these in the order of the step: `accelerate` after each
/// force evaluation, `kick` for the half steps, `drift` for the positions, and
/// `take_impulse` for a force that acted over a whole step (the implicit viscous reaction).
pub trait Motion: fmt::Debug + Send + Sync {
    /// Sets the state's accelerations from the load at `time`.
    fn accelerate(&mut self, s: &mut BodyState, m: Inertia<'_>, load: &Load, time: f64);
    /// Changes the velocities by the impulse `force dt`, `torque dt`.
    fn take_impulse(
        &mut self,
        s: &mut BodyState,
        m: Inertia<'_>,
        load: (Vector3<f64>, Vector3<f64>),
        dt: f64,
    );
    /// Half kick: velocities advanced by `half` s; `time` is the time they then belong to.
    fn kick(&mut self, s: &mut BodyState, half: f64, time: f64);
    /// Positions (and orientation) advanced by `dt` to `t_new` with the half-step velocities.
    fn drift(&mut self, s: &mut BodyState, dt: f64, t_new: f64);
    /// True once the body has come to its stop for good.
    fn stopped(&self) -> bool {
        false
    }
    /// A boxed copy (bodies are cloned with the simulation).
    fn boxed(&self) -> Box<dyn Motion>;
    /// What the motion carries from one step to the next beyond the body's state, for a
    /// checkpoint (empty for a motion that carries nothing).
    fn memory(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Takes back what [`Motion::memory`] gave; false when `m` is not of its form.
    fn recall(&mut self, m: &[f64]) -> bool {
        m.is_empty()
    }
}

/// The motion a scene's `BodyMotion` asks for; `direction` and `normal` are the unit
/// direction of a motion along a path and its bed normal (`shell::Shell`).
pub fn for_scene(
    motion: &BodyMotion,
    direction: Vector3<f64>,
    normal: Vector3<f64>,
) -> Box<dyn Motion> {
    match motion {
        BodyMotion::Sliding {
            friction,
            stop_after,
            ..
        } => Box::new(Sliding {
            direction,
            normal,
            friction: *friction,
            stop_after: *stop_after,
            stopped: false,
            drive: 0.0,
            deceleration: 0.0,
        }),
        BodyMotion::Prescribed { law, .. } => Box::new(Prescribed {
            direction,
            law: law.clone(),
        }),
        BodyMotion::Free => Box::new(Free),
    }
}

/// One degree of freedom along a bed segment: m s'' = (F + m g) . t - mu N sign(s'), with the
/// bed's normal reaction N = -(F + m g) . n taken when positive. No rotation.
#[derive(Clone, Debug)]
struct Sliding {
    direction: Vector3<f64>,
    normal: Vector3<f64>,
    /// Coulomb friction coefficient mu.
    friction: f64,
    /// The body stops for good once s reaches this (m).
    stop_after: Option<f64>,
    stopped: bool,
    /// Drive along the direction and friction deceleration (m/s2) of the last load.
    drive: f64,
    deceleration: f64,
}

impl Sliding {
    /// s'' at the speed `v` under the last load: friction opposes the motion, and holds a
    /// body at rest while the drive is below it.
    fn rate(&self, v: f64) -> f64 {
        let (d, f) = (self.drive, self.deceleration);
        if v == 0.0 {
            if d.abs() <= f {
                0.0
            } else {
                d - f * d.signum()
            }
        } else {
            d - f * v.signum()
        }
    }
}

impl Motion for Sliding {
    fn accelerate(&mut self, s: &mut BodyState, m: Inertia<'_>, load: &Load, _time: f64) {
        let total = load.force + load.gravity * m.mass;
        let normal_reaction = (-total.dot(&self.normal)).max(0.0);
        self.drive = total.dot(&self.direction) / m.mass;
        self.deceleration = self.friction * normal_reaction / m.mass;
        let a = if self.stopped {
            0.0
        } else {
            self.rate(s.speed)
        };
        s.acceleration = self.direction * a;
    }

    fn take_impulse(
        &mut self,
        s: &mut BodyState,
        m: Inertia<'_>,
        (force, _torque): (Vector3<f64>, Vector3<f64>),
        dt: f64,
    ) {
        if self.stopped {
            return;
        }
        let along = force.dot(&self.direction) / m.mass;
        let v = s.speed;
        let w = v + along * dt;
        s.speed = if v == 0.0 {
            // It does not start unless its drive with this force passes friction.
            if (self.drive + along).abs() <= self.deceleration {
                0.0
            } else {
                w
            }
        } else if w * v < 0.0 {
            // A drag does not reverse it.
            0.0
        } else {
            w
        };
        s.velocity = self.direction * s.speed;
    }

    fn kick(&mut self, s: &mut BodyState, half: f64, _time: f64) {
        if self.stopped {
            s.speed = 0.0;
        } else {
            let v = s.speed;
            s.speed = if v == 0.0 {
                self.rate(0.0) * half
            } else {
                let w = v + self.rate(v) * half;
                // Friction alone brings a body to rest; it does not reverse it.
                if w * v < 0.0 && self.drive.abs() <= self.deceleration {
                    0.0
                } else {
                    w
                }
            };
        }
        s.velocity = self.direction * s.speed;
    }

    fn drift(&mut self, s: &mut BodyState, dt: f64, _t_new: f64) {
        let mut x = s.displacement + dt * s.speed;
        if let Some(stop) = self.stop_after
            && x >= stop
        {
            x = stop;
            self.stopped = true;
            s.speed = 0.0;
            s.velocity = Vector3::zeros();
            s.acceleration = Vector3::zeros();
        }
        s.displacement = x;
        s.centre = s.start + self.direction * x;
    }

    fn stopped(&self) -> bool {
        self.stopped
    }

    fn boxed(&self) -> Box<dyn Motion> {
        Box::new(self.clone())
    }

    /// The stop flag and the last load's drive and friction deceleration.
    fn memory(&self) -> Vec<f64> {
        vec![
            f64::from(u8::from(self.stopped)),
            self.drive,
            self.deceleration,
        ]
    }

    fn recall(&mut self, m: &[f64]) -> bool {
        match m {
            &[stopped, drive, deceleration] if stopped == 0.0 || stopped == 1.0 => {
                self.stopped = stopped == 1.0;
                self.drive = drive;
                self.deceleration = deceleration;
                true
            }
            _ => false,
        }
    }
}

/// Displacement s(t) along a direction given by a law; the fluid does not move the body.
#[derive(Clone, Debug)]
struct Prescribed {
    direction: Vector3<f64>,
    law: PrescribedLaw,
}

impl Motion for Prescribed {
    fn accelerate(&mut self, s: &mut BodyState, _m: Inertia<'_>, _load: &Load, time: f64) {
        s.acceleration = self.direction * law_state(&self.law, time).2;
    }

    fn take_impulse(
        &mut self,
        _s: &mut BodyState,
        _m: Inertia<'_>,
        _load: (Vector3<f64>, Vector3<f64>),
        _dt: f64,
    ) {
    }

    fn kick(&mut self, s: &mut BodyState, _half: f64, time: f64) {
        s.speed = law_state(&self.law, time).1;
        s.velocity = self.direction * s.speed;
    }

    /// The law's position, with the mean velocity of the step.
    fn drift(&mut self, s: &mut BodyState, dt: f64, t_new: f64) {
        let x = law_state(&self.law, t_new).0;
        s.speed = if dt > 0.0 {
            (x - s.displacement) / dt
        } else {
            s.speed
        };
        s.velocity = self.direction * s.speed;
        s.displacement = x;
        s.centre = s.start + self.direction * x;
    }

    fn boxed(&self) -> Box<dyn Motion> {
        Box::new(self.clone())
    }
}

/// Free rigid motion under the fluid's force and torque and gravity: M A = F + M g,
/// I alpha = tau - omega x (I omega). Contact with walls is not modelled.
#[derive(Clone, Debug)]
struct Free;

impl Motion for Free {
    fn accelerate(&mut self, s: &mut BodyState, m: Inertia<'_>, load: &Load, _time: f64) {
        s.acceleration = load.force / m.mass + load.gravity;
        let i_world = m.world(&s.rotation);
        let rhs = load.torque - s.omega.cross(&(i_world * s.omega));
        s.alpha = m.angular(&i_world, rhs);
    }

    fn take_impulse(
        &mut self,
        s: &mut BodyState,
        m: Inertia<'_>,
        (force, torque): (Vector3<f64>, Vector3<f64>),
        dt: f64,
    ) {
        s.velocity += force * (dt / m.mass);
        s.omega += m.angular(&m.world(&s.rotation), torque * dt);
    }

    fn kick(&mut self, s: &mut BodyState, half: f64, _time: f64) {
        s.velocity += s.acceleration * half;
        s.omega += s.alpha * half;
    }

    fn drift(&mut self, s: &mut BodyState, dt: f64, _t_new: f64) {
        let step = s.velocity * dt;
        s.displacement += step.norm();
        s.centre += step;
        let turn = Rotation3::new(s.omega * dt);
        s.rotation = turn.matrix() * s.rotation;
        // Keep the rotation orthonormal over long runs.
        let r = Rotation3::from_matrix(&s.rotation);
        s.rotation = *r.matrix();
    }

    fn boxed(&self) -> Box<dyn Motion> {
        Box::new(self.clone())
    }
}

/// (s, u, a) of a prescribed law at time t.
pub fn law_state(law: &PrescribedLaw, t: f64) -> (f64, f64, f64) {
    match law {
        PrescribedLaw::LnCosh { a0, u_t } => {
            let l = SlideLaw { a0: *a0, u_t: *u_t };
            (l.displacement(t), l.velocity(t), l.acceleration(t))
        }
        PrescribedLaw::Series { time, displacement } => {
            let n = time.len();
            if t <= time[0] {
                return (displacement[0], 0.0, 0.0);
            }
            if t >= time[n - 1] {
                return (displacement[n - 1], 0.0, 0.0);
            }
            let k = time.partition_point(|&x| x <= t).clamp(1, n - 1);
            let (t0, t1) = (time[k - 1], time[k]);
            let (s0, s1) = (displacement[k - 1], displacement[k]);
            let u = (s1 - s0) / (t1 - t0);
            (s0 + u * (t - t0), u, 0.0)
        }
    }
}

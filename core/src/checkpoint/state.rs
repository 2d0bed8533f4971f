//! The simulation's state in a checkpoint: everything one step hands to the next. What the
//! builder makes again from the scene (parameters, the model plan, the bodies' shapes and
//! mass properties, the static walls' masses and normals, the grids' layout) is not stored;
//! the grids are sorted again at the restored positions, and the pair lists are rebuilt by
//! the next step before anything reads them.

use super::CheckpointError;
use super::codec::{Decoder, Encoder};
use crate::exclusion::{Excluded, Reason};
use crate::particles::{FluidParticles, WallParticles};
use crate::physics::shifting::Shift;
use crate::real::Real;
use crate::sim::Simulation;
use crate::timestep::DtLimit;
use nalgebra::{Matrix3, Vector3};

fn limit_code(l: DtLimit) -> u8 {
    match l {
        DtLimit::Cfl => 0,
        DtLimit::Force => 1,
        DtLimit::Viscous => 2,
        DtLimit::End => 3,
    }
}

fn limit_of(c: u8) -> Result<DtLimit, CheckpointError> {
    Ok(match c {
        0 => DtLimit::Cfl,
        1 => DtLimit::Force,
        2 => DtLimit::Viscous,
        3 => DtLimit::End,
        _ => return Err(CheckpointError::Malformed("an unknown dt limit")),
    })
}

fn vec3(e: &mut Encoder, v: &Vector3<f64>) {
    v.iter().for_each(|&x| e.f64(x));
}

fn read_vec3(d: &mut Decoder<'_>) -> Result<Vector3<f64>, CheckpointError> {
    Ok(Vector3::new(d.f64()?, d.f64()?, d.f64()?))
}

fn mat3(e: &mut Encoder, m: &Matrix3<f64>) {
    m.iter().for_each(|&x| e.f64(x));
}

fn read_mat3(d: &mut Decoder<'_>) -> Result<Matrix3<f64>, CheckpointError> {
    let mut m = Matrix3::zeros();
    for x in m.iter_mut() {
        *x = d.f64()?;
    }
    Ok(m)
}

fn excluded(e: &mut Encoder, x: &Excluded) {
    e.u32(x.id);
    e.count(x.material);
    e.f64(x.time);
    e.u64(x.step);
    e.f64s(&x.position);
    e.f64s(&x.velocity);
    e.f64(x.density);
    e.f64(x.mass);
    e.u8(match x.reason {
        Reason::Domain => 0,
        Reason::Density => 1,
    });
}

fn read_excluded(d: &mut Decoder<'_>) -> Result<Excluded, CheckpointError> {
    Ok(Excluded {
        id: d.u32()?,
        material: d.u64()? as usize,
        time: d.f64()?,
        step: d.u64()?,
        position: d.f64s()?,
        velocity: d.f64s()?,
        density: d.f64()?,
        mass: d.f64()?,
        reason: match d.u8()? {
            0 => Reason::Domain,
            1 => Reason::Density,
            _ => return Err(CheckpointError::Malformed("an unknown exclusion reason")),
        },
    })
}

/// Appends the state of `sim` at a step boundary.
pub(super) fn encode<T: Real, const D: usize>(sim: &Simulation<T, D>, e: &mut Encoder) {
    e.f64(sim.time);
    e.u64(sim.steps);
    e.f64(sim.next_dt.0);
    e.u8(limit_code(sim.next_dt.1));
    let s = &sim.dt_stats;
    for n in [s.cfl, s.force, s.viscous, s.end] {
        e.u64(n);
    }
    for x in [s.min, s.max, s.sum] {
        e.f64(x);
    }
    let v = &sim.viscous_stats;
    e.u64(v.solves);
    e.u64(v.iterations);
    e.count(v.max_iterations);
    e.f64(v.max_residual);
    e.u64(v.failed);
    e.f64(v.assembly_seconds);
    e.f64(v.cg_seconds);

    let x = &sim.exclusions;
    e.f64s(&x.mass);
    e.count(x.count.len());
    x.count.iter().for_each(|&c| e.count(c));
    e.count(x.out_of_domain);
    e.count(x.density);
    e.bool(x.last.is_some());
    if let Some(l) = &x.last {
        excluded(e, l);
    }

    e.count(sim.bodies.len());
    for b in &sim.bodies {
        let s = &b.state;
        for v in [&s.start, &s.centre, &s.velocity] {
            vec3(e, v);
        }
        mat3(e, &s.rotation);
        for v in [&s.omega, &s.acceleration, &s.alpha, &b.force, &b.torque] {
            vec3(e, v);
        }
        vec3(e, &b.loads.impulse);
        vec3(e, &b.loads.angular_impulse);
        e.f64(b.loads.time);
        e.f64(s.displacement);
        e.f64(s.speed);
        e.f64s(&b.motion_memory());
    }

    let f = &sim.fluid;
    e.vectors(&f.pos);
    e.vectors(&f.vel);
    e.reals(&f.rho);
    e.reals(&f.pres);
    e.reals(&f.mass);
    e.reals(&f.vol);
    e.reals(&f.visc);
    e.reals(&f.shear);
    e.vectors(&f.acc);
    e.reals(&f.drho);
    let dirs: Vec<_> = f.shift.iter().map(|s| s.dir).collect();
    e.vectors(&dirs);
    let drhos: Vec<T> = f.shift.iter().map(|s| s.drho).collect();
    e.reals(&drhos);
    e.count(f.len());
    for (s, &on) in f.shift.iter().zip(&f.surface) {
        e.u8(u8::from(s.surface) | (u8::from(on) << 1));
    }
    e.count(f.len());
    f.material.iter().for_each(|&m| e.u32(u32::from(m)));
    f.id.iter().for_each(|&i| e.u32(i));
    // Mixed precision: a flag, then the f64 positions.
    e.u8(u8::from(f.pos_hi.is_some()));
    if let Some(hi) = &f.pos_hi {
        e.vectors(hi);
    }

    let w = &sim.walls;
    e.vectors(&w.pos);
    e.vectors(&w.vel);
    e.vectors(&w.acc);
    e.reals(&w.pres);
    e.reals(&w.rho);
    e.reals(&w.vol);
    e.vectors(&w.vel_visc);
}

/// Every array of `n`, or an error naming none (the checksum already passed, so a mismatch
/// means a writer of another layout).
fn same_length(n: usize, lengths: &[usize]) -> Result<(), CheckpointError> {
    if lengths.iter().all(|&l| l == n) {
        Ok(())
    } else {
        Err(CheckpointError::Malformed(
            "particle arrays of different lengths",
        ))
    }
}

/// Reads the state [`encode`] wrote into `sim`, a simulation freshly built from the same
/// scene, and sorts its grids at the restored positions.
pub(super) fn decode<T: Real, const D: usize>(
    sim: &mut Simulation<T, D>,
    d: &mut Decoder<'_>,
) -> Result<(), CheckpointError> {
    sim.time = d.f64()?;
    sim.steps = d.u64()?;
    sim.next_dt = (d.f64()?, limit_of(d.u8()?)?);
    let s = &mut sim.dt_stats;
    s.cfl = d.u64()?;
    s.force = d.u64()?;
    s.viscous = d.u64()?;
    s.end = d.u64()?;
    s.min = d.f64()?;
    s.max = d.f64()?;
    s.sum = d.f64()?;
    let v = &mut sim.viscous_stats;
    v.solves = d.u64()?;
    v.iterations = d.u64()?;
    v.max_iterations = d.u64()? as usize;
    v.max_residual = d.f64()?;
    v.failed = d.u64()?;
    v.assembly_seconds = d.f64()?;
    v.cg_seconds = d.f64()?;

    let materials = sim.params.rho0.len();
    let x = &mut sim.exclusions;
    x.mass = d.f64s()?;
    let n = d.count(8)?;
    x.count = (0..n)
        .map(|_| d.u64().map(|c| c as usize))
        .collect::<Result<_, _>>()?;
    if x.mass.len() != materials || x.count.len() != materials {
        return Err(CheckpointError::Malformed(
            "exclusion counts for another number of materials",
        ));
    }
    x.out_of_domain = d.u64()? as usize;
    x.density = d.u64()? as usize;
    x.last = if d.bool()? {
        Some(read_excluded(d)?)
    } else {
        None
    };

    if d.u64()? != sim.bodies.len() as u64 {
        return Err(CheckpointError::Malformed("another number of rigid bodies"));
    }
    for b in &mut sim.bodies {
        let s = &mut b.state;
        s.start = read_vec3(d)?;
        s.centre = read_vec3(d)?;
        s.velocity = read_vec3(d)?;
        s.rotation = read_mat3(d)?;
        s.omega = read_vec3(d)?;
        s.acceleration = read_vec3(d)?;
        s.alpha = read_vec3(d)?;
        b.force = read_vec3(d)?;
        b.torque = read_vec3(d)?;
        b.loads.impulse = read_vec3(d)?;
        b.loads.angular_impulse = read_vec3(d)?;
        b.loads.time = d.f64()?;
        s.displacement = d.f64()?;
        s.speed = d.f64()?;
        if !b.recall_motion(&d.f64s()?) {
            return Err(CheckpointError::Malformed("a body motion of another kind"));
        }
    }

    let mut f = FluidParticles::<T, D> {
        pos: d.vectors()?,
        vel: d.vectors()?,
        rho: d.reals()?,
        pres: d.reals()?,
        mass: d.reals()?,
        vol: d.reals()?,
        visc: d.reals()?,
        shear: d.reals()?,
        acc: d.vectors()?,
        drho: d.reals()?,
        ..FluidParticles::default()
    };
    let dirs = d.vectors::<T, D>()?;
    let drhos = d.reals::<T>()?;
    let n = f.pos.len();
    same_length(
        n,
        &[
            f.vel.len(),
            f.rho.len(),
            f.pres.len(),
            f.mass.len(),
            f.vol.len(),
            f.visc.len(),
            f.shear.len(),
            f.acc.len(),
            f.drho.len(),
            dirs.len(),
            drhos.len(),
            d.count(1)?,
        ],
    )?;
    let mut flags = Vec::with_capacity(n);
    for _ in 0..n {
        let b = d.u8()?;
        if b > 3 {
            return Err(CheckpointError::Malformed("unknown surface flags"));
        }
        flags.push(b);
    }
    f.shift = dirs
        .into_iter()
        .zip(drhos)
        .zip(&flags)
        .map(|((dir, drho), &b)| Shift {
            dir,
            drho,
            surface: b & 1 != 0,
        })
        .collect();
    f.surface = flags.iter().map(|&b| b & 2 != 0).collect();
    // Read only between a drift and the continuity pass of the same step.
    f.moved = vec![nalgebra::SVector::zeros(); n];
    same_length(n, &[d.count(8)?])?;
    f.material = Vec::with_capacity(n);
    for _ in 0..n {
        let m = d.u32()?;
        if m as usize >= materials {
            return Err(CheckpointError::Malformed("a material index out of range"));
        }
        f.material.push(m as u16);
    }
    f.id = (0..n).map(|_| d.u32()).collect::<Result<_, _>>()?;
    let mixed = match d.u8()? {
        0 => false,
        1 => true,
        _ => return Err(CheckpointError::Malformed("unknown mixed-precision flag")),
    };
    if mixed != sim.positions_in_f64() {
        return Err(CheckpointError::Malformed(
            "positions kept in f64 in one of the checkpoint and the run only (mixed precision)",
        ));
    }
    if mixed {
        let hi = d.vectors::<f64, D>()?;
        same_length(n, &[hi.len()])?;
        f.pos_hi = Some(hi);
    }
    sim.fluid = f;

    let built = sim.walls.len();
    let w = WallParticles::<T, D> {
        pos: d.vectors()?,
        vel: d.vectors()?,
        acc: d.vectors()?,
        pres: d.reals()?,
        rho: d.reals()?,
        vol: d.reals()?,
        vel_visc: d.vectors()?,
        mass: std::mem::take(&mut sim.walls.mass),
        normal: std::mem::take(&mut sim.walls.normal),
    };
    same_length(
        built,
        &[
            w.pos.len(),
            w.vel.len(),
            w.acc.len(),
            w.pres.len(),
            w.rho.len(),
            w.vol.len(),
            w.vel_visc.len(),
        ],
    )?;
    sim.walls = w;
    sim.regrid();
    Ok(())
}

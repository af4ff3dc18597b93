//! Which analytic model a 6-revolute URDF chain has: OPW (ortho-parallel basis, spherical wrist;
//! Brandstötter, Angerer and Hofbaur 2014) or the Universal Robots layout ([`super::ur`]), with the model's
//! lengths, joint offsets and sign corrections — read from the joint axes and origins at the zero
//! configuration, then verified: the model's FK times a constant tip transform must equal the chain's FK
//! (the product of the URDF joint transforms, [`SerialChain`]) to [`FK_TOLERANCE`] at [`FK_SAMPLES`]
//! random configurations, or the chain is refused with the largest error found.
//!
//! # Reading the model (all at the URDF's zero configuration; `u_i` axis directions, base frame)
//! OPW: `u1 ∥ z` through the base origin (sign `s1`); `u2 ⟂ u1`, `u3 ∥ u2`, `u4 ⟂ u3`, `u5 ⟂ u4`,
//! `u6 ⟂ u5`, axes 4, 5, 6 meet in the wrist centre `w`. The arm plane's normal is `y1 = ±u2` (the sign that
//! makes `a1 ≥ 0`), `x1 = y1 × z`; `θ1 = atan2(−y1ₓ, y1ᵧ)`; `a1`, `c1` are axis 2's `x1`, `z` coordinates;
//! `b = w · y1`; `c2` and `θ2` from axis 3 relative to axis 2 in the `(x1, z)` plane; the forearm
//! direction `f = ±u4` with `c3 = (w − axis 3) · f ≥ 0` gives `θ2 + θ3` and `a2`; `θ4`, `θ5` are the signed
//! angles turning `y1` into `±u5` about `f` and `f` into `±u6` about `±u5`, the signs chosen to keep
//! `|θ| ≤ π/2`; `c4` is the tip's distance from `w` along axis 6. Offsets are `−θ_i` at zero (snapped to
//! multiples of π/2 within 1e-12), signs compare each URDF axis with the model's.
//!
//! UR: `u1 ∥ z` through the origin, `u2 ⟂ u1`, `u3 ∥ u4 ∥ u2`, `u5 ⟂ u4`, `u6 ⟂ u5`, axes 4 and 5 meet, axes
//! 5 and 6 meet. `n = ±u2` (the sign that makes `d4 > 0`); `d1` is axis 2's height; `a2 < 0`, `a3 < 0`
//! and `θ2`, `θ2 + θ3` from the axis 2→3→4 steps in the `(x1, z)` plane; `±u5` (making `d5 > 0`) gives
//! `θ2 + θ3 + θ4`; `±u6` (making `d6 > 0`) gives `θ5`. θ6's zero and any tip offset go into the constant
//! tip transform in both models.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};

use super::chain::SerialChain;
use super::opw::OpwSolver;
use super::ur::UrParameters;
use super::{Joints, KinematicModel, OpwParameters};

/// Largest FK difference (m and rad) between the detected model and the chain.
pub const FK_TOLERANCE: f64 = 1e-9;
/// Random configurations of the FK check.
pub const FK_SAMPLES: usize = 10_000;
const GEOM_TOL: f64 = 1e-9;

/// The detected model.
#[derive(Debug, Clone)]
pub struct Detected {
    /// OPW or UR.
    pub kinematics: KinematicModel,
    /// The OPW lengths (zero for UR).
    pub opw: OpwParameters,
    /// Joint offsets, rad.
    pub offsets: Joints,
    /// Sign corrections.
    pub signs: [i8; 6],
    /// The chain's tip frame in the model's `tool0`.
    pub tip_in_tool0: Isometry3<f64>,
    /// "OPW" or "UR".
    pub label: &'static str,
    /// The largest FK error of the check, (m, rad).
    pub error: (f64, f64),
}

struct Axes {
    u: [Vector3<f64>; 6],
    p: [Point3<f64>; 6],
    tip: Isometry3<f64>,
}

/// Detects the model of `chain`; the error says which property fails for each model.
pub fn detect(chain: &SerialChain) -> Result<Detected, String> {
    let f = chain.frames(&[0.0; 6]);
    let axes = Axes {
        u: std::array::from_fn(|i| f[i].rotation * chain.joints[i].axis.into_inner()),
        p: std::array::from_fn(|i| Point3::from(f[i].translation.vector)),
        tip: f[6],
    };
    let opw = detect_opw(&axes).and_then(|d| verify(chain, d));
    let opw_reason = match opw {
        Ok(d) => return Ok(d),
        Err(e) => e,
    };
    let ur = detect_ur(&axes).and_then(|d| verify(chain, d));
    match ur {
        Ok(d) => Ok(d),
        Err(ur_reason) => Err(format!(
            "the chain is neither OPW ({opw_reason}) nor UR-type ({ur_reason})"
        )),
    }
}

fn parallel(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    a.cross(b).norm() < GEOM_TOL
}

fn perpendicular(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    a.dot(b).abs() < GEOM_TOL
}

fn sign(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The point of line `i` nearest line `j` and the distance between them (`None` when parallel).
fn meet(a: &Axes, i: usize, j: usize) -> Option<(Point3<f64>, f64)> {
    let (u, v) = (a.u[i], a.u[j]);
    let w0 = a.p[i] - a.p[j];
    let (b, d, e) = (u.dot(&v), u.dot(&w0), v.dot(&w0));
    let den = 1.0 - b * b;
    if den < 1e-12 {
        return None;
    }
    let s = (b * e - d) / den;
    let t = (e - b * d) / den;
    let pi = a.p[i] + s * u;
    let pj = a.p[j] + t * v;
    Some((pi, (pi - pj).norm()))
}

fn require(ok: bool, what: &str) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(what.to_string())
    }
}

/// Axis 1 along the base z axis through the origin; returns `s1`.
fn axis_one(a: &Axes) -> Result<f64, String> {
    let z = Vector3::z();
    require(parallel(&a.u[0], &z), "axis 1 is not the base z axis")?;
    require(
        a.p[0].x.hypot(a.p[0].y) < GEOM_TOL,
        "axis 1 does not pass through the base origin",
    )?;
    Ok(sign(a.u[0].dot(&z)))
}

/// Signed angle turning `from` into `to` about `axis` (all unit, `from`, `to` ⟂ `axis`).
fn angle_about(axis: &Vector3<f64>, from: &Vector3<f64>, to: &Vector3<f64>) -> f64 {
    from.cross(to).dot(axis).atan2(from.dot(to))
}

/// `±v` and the angle from `from` about `axis`, the sign keeping the angle within ±π/2.
fn small_turn(axis: &Vector3<f64>, from: &Vector3<f64>, v: &Vector3<f64>) -> (f64, f64) {
    let a = angle_about(axis, from, v);
    if a.abs() <= FRAC_PI_2 + 1e-12 {
        (1.0, a)
    } else {
        (-1.0, a - PI * sign(a))
    }
}

fn snap(offset: f64) -> f64 {
    let k = (offset / FRAC_PI_2).round();
    let o = if (offset - k * FRAC_PI_2).abs() < 1e-12 {
        k * FRAC_PI_2
    } else {
        offset
    };
    // −0.0 reads badly in files and messages.
    if o == 0.0 {
        0.0
    } else {
        o
    }
}

fn detect_opw(a: &Axes) -> Result<Detected, String> {
    let z = Vector3::z();
    let s1 = axis_one(a)?;
    let u = &a.u;
    require(
        perpendicular(&u[1], &u[0]),
        "axes 1 and 2 are not perpendicular",
    )?;
    require(parallel(&u[2], &u[1]), "axes 2 and 3 are not parallel")?;
    require(
        perpendicular(&u[3], &u[2]),
        "axes 3 and 4 are not perpendicular",
    )?;
    require(
        perpendicular(&u[4], &u[3]),
        "axes 4 and 5 are not perpendicular",
    )?;
    require(
        perpendicular(&u[5], &u[4]),
        "axes 5 and 6 are not perpendicular",
    )?;
    let (w, d45) = meet(a, 3, 4).ok_or("axes 4 and 5 are parallel")?;
    require(d45 < GEOM_TOL, "axes 4 and 5 do not intersect")?;
    let (w6, d56) = meet(a, 4, 5).ok_or("axes 5 and 6 are parallel")?;
    require(d56 < GEOM_TOL, "axes 5 and 6 do not intersect")?;
    require(
        (w - w6).norm() < GEOM_TOL,
        "axes 4, 5 and 6 do not meet in one point",
    )?;
    let mut y1 = u[1];
    if y1.cross(&z).dot(&a.p[1].coords) < 0.0 {
        y1 = -y1;
    }
    let x1 = y1.cross(&z);
    let s2 = sign(u[1].dot(&y1));
    let t1 = (-y1.x).atan2(y1.y);
    let (a1, c1, b) = (a.p[1].coords.dot(&x1), a.p[1].z, w.coords.dot(&y1));
    let d23 = a.p[2] - a.p[1];
    let c2 = d23.dot(&x1).hypot(d23.dot(&z));
    require(c2 > GEOM_TOL, "axes 2 and 3 coincide")?;
    let t2 = d23.dot(&x1).atan2(d23.dot(&z));
    let d3w = w - a.p[2];
    let mut fwd = u[3];
    if d3w.dot(&fwd) < 0.0 {
        fwd = -fwd;
    }
    let c3 = d3w.dot(&fwd);
    let x = fwd.dot(&x1).atan2(fwd.dot(&z));
    let a2 = d3w.dot(&(x.cos() * x1 - x.sin() * z));
    let (s5, t4) = small_turn(&fwd, &y1, &u[4]);
    let y5 = s5 * u[4];
    let (s6, t5) = small_turn(&y5, &fwd, &u[5]);
    let z6 = s6 * u[5];
    let c4 = (a.tip.translation.vector - w.coords).dot(&z6);
    let theta = [t1, t2, x - t2, t4, t5, 0.0];
    let signs = [s1, s2, sign(u[2].dot(&y1)), sign(u[3].dot(&fwd)), s5, s6];
    Ok(Detected {
        kinematics: KinematicModel::Opw,
        opw: OpwParameters {
            a1,
            a2,
            b,
            c1,
            c2,
            c3,
            c4,
        },
        offsets: theta.map(|t| snap(-t)),
        signs: signs.map(|s| s as i8),
        tip_in_tool0: Isometry3::identity(),
        label: "OPW",
        error: (0.0, 0.0),
    })
}

fn detect_ur(a: &Axes) -> Result<Detected, String> {
    let z = Vector3::z();
    let s1 = axis_one(a)?;
    let u = &a.u;
    require(
        perpendicular(&u[1], &u[0]),
        "axes 1 and 2 are not perpendicular",
    )?;
    require(parallel(&u[2], &u[1]), "axes 2 and 3 are not parallel")?;
    require(parallel(&u[3], &u[1]), "axes 2 and 4 are not parallel")?;
    require(
        perpendicular(&u[4], &u[3]),
        "axes 4 and 5 are not perpendicular",
    )?;
    require(
        perpendicular(&u[5], &u[4]),
        "axes 5 and 6 are not perpendicular",
    )?;
    let (i45, d45) = meet(a, 4, 3).ok_or("axes 4 and 5 are parallel")?;
    require(d45 < GEOM_TOL, "axes 4 and 5 do not intersect")?;
    let (i56, d56) = meet(a, 5, 4).ok_or("axes 5 and 6 are parallel")?;
    require(d56 < GEOM_TOL, "axes 5 and 6 do not intersect")?;
    let mut n = u[1];
    if i45.coords.dot(&n) < 0.0 {
        n = -n;
    }
    let d4 = i45.coords.dot(&n);
    let t1 = n.x.atan2(-n.y);
    let x1 = Vector3::new(t1.cos(), t1.sin(), 0.0);
    let planar = |v: Vector3<f64>| (v.dot(&x1), v.dot(&z));
    let (v23, v34) = (planar(a.p[2] - a.p[1]), planar(a.p[3] - a.p[2]));
    let (a2, a3) = (-v23.0.hypot(v23.1), -v34.0.hypot(v34.1));
    require(
        a2 < -GEOM_TOL && a3 < -GEOM_TOL,
        "axes 2, 3 and 4 do not form two links",
    )?;
    let t2 = (-v23.1).atan2(-v23.0);
    let t23 = (-v34.1).atan2(-v34.0);
    let mut z4 = u[4];
    if (i56 - i45).dot(&z4) < 0.0 {
        z4 = -z4;
    }
    let d5 = (i56 - i45).dot(&z4);
    // z4 = (sin θ234, −cos θ234) in the (x1, up) plane.
    let t234 = z4.dot(&x1).atan2(-z4.dot(&z));
    let x4 = t234.cos() * x1 + t234.sin() * z;
    let mut z5 = u[5];
    if (a.tip.translation.vector - i56.coords).dot(&z5) < 0.0 {
        z5 = -z5;
    }
    let d6 = (a.tip.translation.vector - i56.coords).dot(&z5);
    let t5 = (-z5.dot(&x4)).atan2(z5.dot(&n));
    let theta = [t1, t2, t23 - t2, t234 - t23, t5, 0.0];
    let signs = [
        s1,
        sign(u[1].dot(&n)),
        sign(u[2].dot(&n)),
        sign(u[3].dot(&n)),
        sign(u[4].dot(&z4)),
        sign(u[5].dot(&z5)),
    ];
    let d1 = a.p[1].z;
    Ok(Detected {
        kinematics: KinematicModel::Ur(UrParameters {
            d1,
            a2,
            a3,
            d4,
            d5,
            d6,
        }),
        opw: OpwParameters::default(),
        offsets: theta.map(|t| snap(-t)),
        signs: signs.map(|s| s as i8),
        tip_in_tool0: Isometry3::identity(),
        label: "UR",
        error: (0.0, 0.0),
    })
}

/// The model's `tool0` at controller angles `q`.
fn model_fk(d: &Detected, q: &Joints) -> Option<Isometry3<f64>> {
    match d.kinematics {
        KinematicModel::Opw => OpwSolver::new(&d.opw, &d.offsets, &d.signs).forward(q),
        KinematicModel::Ur(ur) => {
            let theta: Joints =
                std::array::from_fn(|i| f64::from(d.signs[i]) * q[i] - d.offsets[i]);
            ur.forward(&theta)
        }
    }
}

/// Sets the tip transform and checks the model against the chain at [`FK_SAMPLES`] configurations.
fn verify(chain: &SerialChain, mut d: Detected) -> Result<Detected, String> {
    let zero = model_fk(&d, &[0.0; 6]).ok_or("the detected model has no FK")?;
    d.tip_in_tool0 = zero.inverse() * chain.fk(&[0.0; 6]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2014);
    let opw = OpwSolver::new(&d.opw, &d.offsets, &d.signs);
    let (mut dp, mut dr) = (0.0f64, 0.0f64);
    for _ in 0..FK_SAMPLES {
        let q: Joints = std::array::from_fn(|_| rng.random_range(-PI..PI));
        let m = match d.kinematics {
            KinematicModel::Opw => opw.forward(&q),
            KinematicModel::Ur(_) => model_fk(&d, &q),
        };
        let m = m.ok_or("the detected model has no FK")? * d.tip_in_tool0;
        let c = chain.fk(&q);
        dp = dp.max((m.translation.vector - c.translation.vector).norm());
        dr = dr.max(m.rotation.angle_to(&c.rotation));
    }
    if dp > FK_TOLERANCE || dr > FK_TOLERANCE {
        return Err(format!(
            "its {} model differs from the URDF chain by up to {dp:.3e} m / {dr:.3e} rad",
            d.label
        ));
    }
    d.error = (dp, dr);
    Ok(d)
}

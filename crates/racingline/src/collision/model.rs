//! [`CollisionModel`]: the cell built once — static solids (the robot's base, obstacles, the workpiece)
//! in a bounding-volume hierarchy, the floor as a half-space, the moving solids (links 1–6, the tool) with
//! their frames — and the configuration queries [`CollisionModel::check`] and
//! [`CollisionModel::clearance`] (`query.rs`). The motion check is in `motion.rs`.

use nalgebra::{Isometry3, Translation3};
use rand::{Rng, SeedableRng};

use super::engine::{self, Aabb, Geom, Tree};
use super::{CollisionSettings, LinkModel, Solid, ToolBody};
use crate::error::{Error, Result};
use crate::kinematics::chain::SerialChain;
use crate::kinematics::Joints;

/// Which tool solid meets the workpiece how (module docs, "Modes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The tool tip may touch the workpiece (the task is being processed).
    Processing,
    /// Everything keeps the margin; the tip solid stops short of the tip point.
    Supporting,
}

/// Two solids closer than the margin.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// The moving solid (a link or tool solid).
    pub a: String,
    /// The other solid (an obstacle, the floor, the workpiece, the base or another link).
    pub b: String,
    /// Their distance, m (0 when they touch or overlap).
    pub distance: f64,
}

/// The smallest distance over the checked pairs and the pair that has it.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// The distance, m (0 in contact).
    pub distance: f64,
    /// The moving solid of the closest pair.
    pub a: String,
    /// The other solid.
    pub b: String,
}

/// A solid of the model: its geometry, name, and where it sits.
#[derive(Debug, Clone)]
pub(crate) struct Body {
    pub name: String,
    pub geom: Geom,
    /// Frame index: 0 the base, 1–6 joints 1–6, 7 the flange (see [`CollisionModel::frames`]).
    pub frame: usize,
    /// The parry shape in that frame (the solid's pose times the shape's local pose).
    pub offset: Isometry3<f64>,
    /// Chain neighbourhood group: link index 0–6, 7 the tool shaft, 8 the tip (7 without a shaft).
    pub group: usize,
    /// A tool-tip solid (the processing one may touch the workpiece).
    pub is_tip: bool,
    /// The solid as given (shape and pose in its frame), for drawing and independent re-checks.
    pub solid: Solid,
}

/// A static solid posed in the world once.
#[derive(Debug, Clone)]
pub(crate) struct Fixed {
    pub name: String,
    /// The solid in the cell frame (shape frame without the library's local pose).
    pub solid: Solid,
    pub geom: Geom,
    pub pose: parry3d_f64::math::Pose,
    pub aabb: Aabb,
    /// Robot link 0 (its neighbours are link 1 and the floor).
    pub is_base: bool,
    pub is_workpiece: bool,
}

/// The cell's solids and the queries on them (module docs of [`crate::collision`]).
pub struct CollisionModel {
    pub(crate) chain: SerialChain,
    pub(crate) base: Isometry3<f64>,
    pub(crate) settings: CollisionSettings,
    /// Moving solids; `by_mode[m]` lists those of mode m (the two tip variants differ).
    pub(crate) moving: Vec<Body>,
    pub(crate) by_mode: [Vec<usize>; 2],
    /// Static solids (base link, obstacles, workpiece) and their hierarchy.
    pub(crate) fixed: Vec<Fixed>,
    pub(crate) tree: Tree,
    /// The floor (world pose) when there is one.
    pub(crate) floor: Option<parry3d_f64::math::Pose>,
    pub(crate) floor_geom: Geom,
    /// `skip[m][f]`: moving solid m may touch static solid f (index `fixed.len()` is the floor).
    pub(crate) skip: Vec<Vec<bool>>,
    /// Moving pairs checked, per mode.
    pub(crate) self_pairs: [Vec<(usize, usize)>; 2],
    /// The same pairs as positions in `by_mode[m]` (the order the queries pose the solids in).
    pub(crate) self_slots: [Vec<(usize, usize)>; 2],
    /// `reach[j]`: bound on the distance of any moving point beyond joint j+1 from that joint's axis, m.
    pub(crate) reach: [f64; 6],
    /// `rates[i][j]`: the same bound for the points of moving solid `i` alone (0 when joint j+1 does not
    /// move it); `reach[j]` is the largest over `i` (`motion.rs`).
    pub(crate) rates: Vec<[f64; 6]>,
}

impl std::fmt::Debug for CollisionModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionModel")
            .field("moving", &self.moving.len())
            .field("fixed", &self.fixed.len())
            .field("floor", &self.settings.floor)
            .finish()
    }
}

/// The other solid of a pair: the floor, a static solid or a moving one (indices into the model's lists).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Other {
    Floor,
    Fixed(usize),
    Moving(usize),
}

pub(crate) fn mode_index(mode: Mode) -> usize {
    match mode {
        Mode::Processing => 0,
        Mode::Supporting => 1,
    }
}

fn body(solid: &Solid, frame: usize, group: usize, field: &str) -> Result<Body> {
    let shape = solid.shape.clone().validated(field)?;
    Ok(Body {
        geom: Geom::new(&shape)?,
        name: solid.name.clone(),
        frame,
        offset: solid.pose * Geom::local(&shape),
        group,
        is_tip: false,
        solid: Solid::new(solid.name.clone(), shape, solid.pose),
    })
}

impl CollisionModel {
    /// The model of a robot (`chain` with its `base` pose in the cell frame), its link solids, its tool,
    /// the obstacles (cell frame), the workpiece's body (cell frame) and the settings. Refuses invalid
    /// shapes (the solid and field named), unknown names in `settings.allow`, a link model without seven
    /// links.
    pub fn new(
        chain: SerialChain,
        base: Isometry3<f64>,
        links: &LinkModel,
        tool: Option<&ToolBody>,
        obstacles: &[Solid],
        workpiece: Option<&Solid>,
        settings: CollisionSettings,
    ) -> Result<CollisionModel> {
        settings.validate()?;
        let mut moving = Vec::new();
        let mut fixed = Vec::new();
        let place = |s: &Solid, f: &str, base_link: bool, wp: bool, pose: Isometry3<f64>| {
            let b = body(s, 0, 0, f)?;
            let p = engine::pose(&(pose * b.offset));
            let mut solid = b.solid.clone();
            solid.pose = pose * solid.pose;
            Ok::<_, Error>(Fixed {
                solid,
                aabb: b.geom.aabb(&p),
                name: b.name,
                geom: b.geom,
                pose: p,
                is_base: base_link,
                is_workpiece: wp,
            })
        };
        for (i, solids) in links.links.iter().enumerate() {
            for (k, s) in solids.iter().enumerate() {
                let f = format!("links[{i}][{k}] {}", s.name);
                if i == 0 {
                    fixed.push(place(s, &f, true, false, base)?);
                } else {
                    moving.push(body(s, i, i, &f)?);
                }
            }
        }
        let mut by_mode = [Vec::new(), Vec::new()];
        by_mode[0] = (0..moving.len()).collect();
        by_mode[1] = by_mode[0].clone();
        if let Some(t) = tool {
            let (shaft, tip, support) = t.solids(settings.margin)?;
            let tip_group = if shaft.is_some() { 8 } else { 7 };
            if let Some(s) = shaft {
                by_mode.iter_mut().for_each(|m| m.push(moving.len()));
                moving.push(body(&s, 7, 7, "tool")?);
            }
            let mut tip_body = |s: &Solid, mode: usize| -> Result<()> {
                by_mode[mode].push(moving.len());
                let mut b = body(s, 7, tip_group, "tool")?;
                b.is_tip = mode == 0;
                moving.push(b);
                Ok(())
            };
            tip_body(&tip, 0)?;
            if let Some(s) = support {
                tip_body(&s, 1)?;
            }
        }
        for (i, s) in obstacles.iter().enumerate() {
            fixed.push(place(
                s,
                &format!("obstacles[{i}] {}", s.name),
                false,
                false,
                Isometry3::identity(),
            )?);
        }
        if let Some(w) = workpiece {
            fixed.push(place(
                w,
                "workpiece.body",
                false,
                true,
                Isometry3::identity(),
            )?);
        }
        let floor = settings
            .floor
            .map(|z| engine::pose(&(base * Translation3::new(0.0, 0.0, z))));
        let tree = Tree::new(&fixed.iter().map(|f| f.aabb).collect::<Vec<_>>());
        let m = settings.margin;
        moving.iter_mut().for_each(|b| b.geom.grow(m));
        fixed.iter_mut().for_each(|f| f.geom.grow(m));
        let mut floor_geom = Geom::floor();
        floor_geom.grow(m);
        let mut model = CollisionModel {
            chain,
            base,
            settings,
            moving,
            by_mode,
            fixed,
            tree,
            floor,
            floor_geom,
            skip: Vec::new(),
            self_pairs: [Vec::new(), Vec::new()],
            self_slots: [Vec::new(), Vec::new()],
            reach: [0.0; 6],
            rates: Vec::new(),
        };
        model.build_pairs()?;
        model.rates = model.body_rates();
        model.reach = std::array::from_fn(|j| model.rates.iter().map(|r| r[j]).fold(0.0, f64::max));
        Ok(model)
    }

    /// The allowed-pair matrix against static solids and the moving pairs checked per mode.
    fn build_pairs(&mut self) -> Result<()> {
        let allow = &self.settings.allow;
        let known = |n: &str| {
            n == "floor"
                || self.moving.iter().any(|m| m.name == n)
                || self.fixed.iter().any(|f| f.name == n)
        };
        for (k, (a, b)) in allow.iter().enumerate() {
            for n in [a, b] {
                if !known(n) {
                    return Err(Error::invalid(
                        format!("collision.allow[{k}]"),
                        None,
                        n,
                        "names no solid of the cell (links base, link1..link6, tool, tool-tip, floor, \
                         workpiece, the obstacles)",
                    ));
                }
            }
        }
        let allowed = |x: &str, y: &str| {
            allow
                .iter()
                .any(|(a, b)| (a == x && b == y) || (a == y && b == x))
        };
        self.skip = self
            .moving
            .iter()
            .map(|m| {
                let mut row: Vec<bool> = self
                    .fixed
                    .iter()
                    .map(|f| {
                        allowed(&m.name, &f.name)
                            || (f.is_base && m.group == 1)
                            || (f.is_workpiece && m.is_tip)
                    })
                    .collect();
                row.push(allowed(&m.name, "floor"));
                row
            })
            .collect();
        for (m, ids) in self.by_mode.iter().enumerate() {
            let mut pairs = Vec::new();
            for (x, &i) in ids.iter().enumerate() {
                for &j in &ids[x + 1..] {
                    let (a, b) = (&self.moving[i], &self.moving[j]);
                    if a.group.abs_diff(b.group) > 1
                        && !allowed(&a.name, &b.name)
                        && !self.never_closer(i, j)
                    {
                        pairs.push((i, j));
                    }
                }
            }
            let slot = |i: usize| ids.iter().position(|&x| x == i).expect("solid of the mode");
            self.self_slots[m] = pairs.iter().map(|&(i, j)| (slot(i), slot(j))).collect();
            self.self_pairs[m] = pairs;
        }
        Ok(())
    }

    /// Whether the moving pair `(i, j)` may be skipped: a proof by geometry (the farther solid's bounding
    /// ball has its centre on every joint axis between the two, so it does not move relative to the nearer
    /// solid; for a ball the distance is then constant, otherwise bounded below by the ball's) and 500
    /// random configurations agree that the pair never comes within the margin or never changes distance.
    fn never_closer(&self, i: usize, j: usize) -> bool {
        let (near, far) = if self.moving[i].frame <= self.moving[j].frame {
            (i, j)
        } else {
            (j, i)
        };
        let (a, b) = (&self.moving[near], &self.moving[far]);
        let Some(centre) = self.fixed_in(b.offset.translation.vector, b.frame, a.frame) else {
            return false;
        };
        let ball = Geom::new(&super::Shape::Sphere {
            radius: b.geom.reach().max(1e-9),
        })
        .unwrap();
        let exact = b.geom.is_ball();
        let pa = engine::pose(&a.offset);
        let pb = engine::pose(&Isometry3::translation(centre.x, centre.y, centre.z));
        let d0 = a
            .geom
            .distance_upto(&pa, &ball, &pb, f64::INFINITY)
            .unwrap_or(0.0);
        if !exact && d0 <= self.settings.margin {
            return false;
        }
        // Sampling must agree.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        (0..500).all(|_| {
            let q: Joints = std::array::from_fn(|_| {
                rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
            });
            let f = self.frames(&q);
            let (p1, p2) = (
                engine::pose(&(f[a.frame] * a.offset)),
                engine::pose(&(f[b.frame] * b.offset)),
            );
            let d = a
                .geom
                .distance_upto(&p1, &b.geom, &p2, f64::INFINITY)
                .unwrap_or(0.0);
            if exact {
                (d - d0).abs() < 1e-6
            } else {
                d > self.settings.margin
            }
        })
    }

    /// The point `p` of frame `from` in frame `to` (< `from`) when it stays put whatever the joints between
    /// (it lies on each of their axes), else `None`. Frames: 1–6 joints, 7 the flange.
    fn fixed_in(
        &self,
        p: nalgebra::Vector3<f64>,
        from: usize,
        to: usize,
    ) -> Option<nalgebra::Vector3<f64>> {
        let mut p = p;
        let mut f = from;
        if f == 7 && to < 7 {
            p = self.chain.tip.transform_vector(&p) + self.chain.tip.translation.vector;
            f = 6;
        }
        while f > to {
            let joint = &self.chain.joints[f - 1];
            if p.cross(&joint.axis).norm() > 1e-12 {
                return None;
            }
            p = joint.origin.transform_vector(&p) + joint.origin.translation.vector;
            f -= 1;
        }
        Some(p)
    }

    /// Whether `name` is a moving solid (a link 1–6 or tool solid).
    pub(crate) fn is_moving(&self, name: &str) -> bool {
        self.moving.iter().any(|b| b.name == name)
    }

    /// The settings the model was built with.
    pub fn settings(&self) -> &CollisionSettings {
        &self.settings
    }

    /// The world frames of the robot at `q`: 0 the base, 1–6 joints 1–6 (after their rotation), 7 the flange.
    pub fn frames(&self, q: &Joints) -> [Isometry3<f64>; 8] {
        let f = self.chain.frames(q);
        let mut out = [self.base; 8];
        // A base at the cell origin (the usual case) changes nothing: skip the seven products.
        let at_origin = self.base == Isometry3::identity();
        for k in 0..7 {
            out[k + 1] = if at_origin { f[k] } else { self.base * f[k] };
        }
        out
    }

    /// Every solid of `mode` at `q` in the cell frame: the static ones (base link, obstacles, workpiece)
    /// first, then the moving ones (links, tool) — for drawing and for re-checks with another library.
    /// The floor is not listed (see [`CollisionModel::floor_height`]).
    pub fn solids(&self, q: &Joints, mode: Mode) -> Vec<Solid> {
        let frames = self.frames(q);
        let mut out: Vec<Solid> = self.fixed.iter().map(|f| f.solid.clone()).collect();
        for &i in &self.by_mode[mode_index(mode)] {
            let b = &self.moving[i];
            let mut s = b.solid.clone();
            s.pose = frames[b.frame] * s.pose;
            out.push(s);
        }
        out
    }

    /// How many moving solids [`CollisionModel::solids`] lists last in `mode`.
    pub fn moving_count(&self, mode: Mode) -> usize {
        self.by_mode[mode_index(mode)].len()
    }

    /// The floor as `(base pose, z)`: the plane `z` of the robot base frame, when there is a floor.
    pub fn floor_height(&self) -> Option<(Isometry3<f64>, f64)> {
        self.settings.floor.map(|z| (self.base, z))
    }

    /// The pairs checked in `mode`, as indices into [`CollisionModel::solids`]' list (`None` for the
    /// floor): every moving solid against every static one and the floor unless allowed, and the moving
    /// pairs that are not neighbours and not proved never to come closer.
    pub fn checked_pairs(&self, mode: Mode) -> Vec<(usize, Option<usize>)> {
        let ids = &self.by_mode[mode_index(mode)];
        let nf = self.fixed.len();
        let at = |i: usize| nf + ids.iter().position(|&x| x == i).expect("solid of the mode");
        let mut out = Vec::new();
        for &i in ids {
            if self.floor.is_some() && !self.skip[i][nf] {
                out.push((at(i), None));
            }
            out.extend(
                (0..nf)
                    .filter(|&f| !self.skip[i][f])
                    .map(|f| (at(i), Some(f))),
            );
        }
        out.extend(
            self.self_pairs[mode_index(mode)]
                .iter()
                .map(|&(i, j)| (at(i), Some(at(j)))),
        );
        out
    }
}

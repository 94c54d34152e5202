//! Reference frames related through a tree of orientations.
//!
//! Each frame but a root is oriented relative to its parent by a direction cosine matrix (DCM) and an
//! angular velocity, both derived from the orientation (a simple rotation about an axis or a
//! body-fixed sequence of three). DCMs between any two related frames are composed along the tree.

use crate::arena::{self, Expr};
use crate::vector::Vector;
use std::collections::HashMap;

/// A 3x3 matrix of expressions.
pub type Mat3 = [[Expr; 3]; 3];

/// A reference frame: a small `Copy` id into the current arena's frame table.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct ReferenceFrame(pub(crate) u32);

#[derive(Clone, Debug)]
pub(crate) struct Orientation {
    pub parent: ReferenceFrame,
    /// `dcm[i][j] = child_i . parent_j`.
    pub dcm: Mat3,
    /// Angular velocity of the child in the parent, in child components.
    pub omega: [Expr; 3],
}

#[derive(Clone, Debug)]
pub(crate) struct FrameData {
    pub name: String,
    pub orientation: Option<Orientation>,
}

/// The frame table of one arena.
#[derive(Default)]
pub struct Frames {
    pub(crate) frames: Vec<FrameData>,
    pub(crate) dcm_memo: HashMap<(ReferenceFrame, ReferenceFrame), Mat3>,
}

/// Two frames that are not connected through orientations.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("frames `{0}` and `{1}` are not related by any chain of orientations")]
pub struct UnrelatedFrames(pub String, pub String);

fn zero() -> Expr {
    Expr::zero()
}

fn identity() -> Mat3 {
    let (o, z) = (Expr::one(), zero());
    [[o, z, z], [z, o, z], [z, z, o]]
}

/// Matrix product `a * b`.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[zero(); 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = Expr::sum((0..3).map(|k| a[i][k] * b[k][j]));
        }
    }
    out
}

/// Transpose.
pub fn transpose(a: &Mat3) -> Mat3 {
    let mut out = *a;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[j][i];
        }
    }
    out
}

/// `a * v`.
pub fn mat_vec(a: &Mat3, v: &[Expr; 3]) -> [Expr; 3] {
    [0, 1, 2].map(|i| Expr::sum((0..3).map(|k| a[i][k] * v[k])))
}

/// DCM of a frame rotated by `angle` about the unit `axis` (components in the parent):
/// `dcm[i][j] = rotated(e_i) . e_j` by Rodrigues' formula.
fn axis_dcm(axis: [Expr; 3], angle: Expr) -> Mat3 {
    let (c, s) = (angle.cos(), angle.sin());
    let mut m = [[zero(); 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        let mut e = [zero(); 3];
        e[i] = Expr::one();
        let kxe = crate::vector::cross3(&axis, &e);
        for (j, x) in row.iter_mut().enumerate() {
            *x = e[j] * c + kxe[j] * s + axis[j] * axis[i] * (1 - c);
        }
    }
    m
}

fn basis(axis: usize) -> [Expr; 3] {
    let mut e = [zero(); 3];
    e[axis] = Expr::one();
    e
}

fn parse_sequence(seq: &str) -> [usize; 3] {
    let axes: Vec<usize> = seq
        .chars()
        .map(|c| match c {
            '1' | 'x' | 'X' => 0,
            '2' | 'y' | 'Y' => 1,
            '3' | 'z' | 'Z' => 2,
            _ => panic!("body-fixed sequence `{seq}`: `{c}` is not an axis (use 1, 2, 3)"),
        })
        .collect();
    assert!(
        axes.len() == 3 && axes[0] != axes[1] && axes[1] != axes[2],
        "body-fixed sequence `{seq}` must name three axes with no two consecutive equal"
    );
    [axes[0], axes[1], axes[2]]
}

impl ReferenceFrame {
    /// A new frame with no orientation yet (a root until oriented).
    pub fn new(name: &str) -> ReferenceFrame {
        arena::with_mut(|a| {
            let id = ReferenceFrame(a.frames.frames.len() as u32);
            a.frames.frames.push(FrameData { name: name.to_string(), orientation: None });
            id
        })
    }

    /// Every frame of the current arena, in creation order.
    pub(crate) fn all() -> Vec<ReferenceFrame> {
        arena::with(|a| (0..a.frames.frames.len() as u32).map(ReferenceFrame).collect())
    }

    /// The frame's name.
    pub fn name(self) -> String {
        arena::with(|a| a.frames.frames[self.0 as usize].name.clone())
    }

    fn set_orientation(self, o: Orientation) {
        arena::with_mut(|a| {
            let f = &mut a.frames.frames[self.0 as usize];
            assert!(f.orientation.is_none(), "frame `{}` is already oriented", f.name);
            f.orientation = Some(o);
        })
    }

    /// A frame rotated from `parent` by `angle` about `axis` (a unit vector; any frame it is
    /// expressed in is fine). Angular velocity `angle' * axis`.
    pub fn orient_axis(self, parent: ReferenceFrame, axis: &Vector, angle: Expr) -> ReferenceFrame {
        let k = axis.express(parent).expect("axis must be expressible in the parent frame");
        let k = k.components(parent);
        let w = angle.dt();
        self.set_orientation(Orientation { parent, dcm: axis_dcm(k, angle), omega: k.map(|x| x * w) });
        self
    }

    /// Body-fixed rotation sequence such as `"123"` or `"313"` through `angles`, each about an axis of
    /// the frame produced by the previous rotations.
    pub fn orient_body_fixed(
        self,
        parent: ReferenceFrame,
        angles: [Expr; 3],
        sequence: &str,
    ) -> ReferenceFrame {
        let axes = parse_sequence(sequence);
        let r: Vec<Mat3> = (0..3).map(|i| axis_dcm(basis(axes[i]), angles[i])).collect();
        // child <- parent is r3 r2 r1; angular velocity in child components:
        // r3 r2 (a1' e1) + r3 (a2' e2) + a3' e3.
        let dcm = mat_mul(&r[2], &mat_mul(&r[1], &r[0]));
        let w: Vec<[Expr; 3]> = (0..3).map(|i| basis(axes[i]).map(|x| x * angles[i].dt())).collect();
        let part1 = mat_vec(&r[2], &mat_vec(&r[1], &w[0]));
        let part2 = mat_vec(&r[2], &w[1]);
        let omega = [0, 1, 2].map(|i| part1[i] + part2[i] + w[2][i]);
        self.set_orientation(Orientation { parent, dcm, omega });
        self
    }

    /// The `i`-th basis vector (0-based).
    pub fn unit(self, i: usize) -> Vector {
        Vector::from_components(self, basis(i))
    }

    /// First basis vector.
    pub fn x(self) -> Vector {
        self.unit(0)
    }
    /// Second basis vector.
    pub fn y(self) -> Vector {
        self.unit(1)
    }
    /// Third basis vector.
    pub fn z(self) -> Vector {
        self.unit(2)
    }

    /// Chain of frames from `self` up to its root, with `self` first.
    fn ancestors(self) -> Vec<ReferenceFrame> {
        arena::with(|a| {
            let mut out = vec![self];
            let mut f = self;
            while let Some(o) = &a.frames.frames[f.0 as usize].orientation {
                f = o.parent;
                out.push(f);
            }
            out
        })
    }

    /// Number of orientations between this frame and its root.
    pub fn depth(self) -> usize {
        self.ancestors().len() - 1
    }

    fn orientation(self) -> Option<Orientation> {
        arena::with(|a| a.frames.frames[self.0 as usize].orientation.clone())
    }

    /// The frames from `self` and from `other` up to (not including) their nearest common ancestor.
    fn paths_to_common_ancestor(
        self,
        other: ReferenceFrame,
    ) -> Result<(Vec<ReferenceFrame>, Vec<ReferenceFrame>), UnrelatedFrames> {
        let up = self.ancestors();
        let other_up = other.ancestors();
        let common = up
            .iter()
            .find(|f| other_up.contains(f))
            .copied()
            .ok_or_else(|| UnrelatedFrames(self.name(), other.name()))?;
        let below = |chain: Vec<ReferenceFrame>| chain.into_iter().take_while(|f| *f != common).collect();
        Ok((below(up), below(other_up)))
    }

    /// The direction cosine matrix `dcm[i][j] = self_i . other_j`, so `[v]_self = dcm [v]_other`.
    pub fn dcm(self, other: ReferenceFrame) -> Result<Mat3, UnrelatedFrames> {
        if self == other {
            return Ok(identity());
        }
        if let Some(m) = arena::with(|a| a.frames.dcm_memo.get(&(self, other)).copied()) {
            return Ok(m);
        }
        let (up, other_up) = self.paths_to_common_ancestor(other)?;
        let to_common = |chain: &[ReferenceFrame]| -> Mat3 {
            // dcm(f <- common) for the first frame of the chain.
            let mut m = identity();
            for f in chain {
                m = mat_mul(&m, &f.orientation().expect("non-root frame").dcm);
            }
            m
        };
        let m = mat_mul(&to_common(&up), &transpose(&to_common(&other_up)));
        arena::with_mut(|a| {
            a.frames.dcm_memo.insert((self, other), m);
            a.frames.dcm_memo.insert((other, self), transpose(&m));
        });
        Ok(m)
    }

    /// Angular velocity of `self` in `other`.
    pub fn ang_vel_in(self, other: ReferenceFrame) -> Result<Vector, UnrelatedFrames> {
        // w_self/other = w_self/common - w_other/common, each a sum along the tree.
        let (up, other_up) = self.paths_to_common_ancestor(other)?;
        let to_common = |chain: &[ReferenceFrame]| -> Vector {
            let mut w = Vector::zero();
            for f in chain {
                w = w + Vector::from_components(*f, f.orientation().expect("non-root frame").omega);
            }
            w
        };
        Ok(to_common(&up) - to_common(&other_up))
    }

    /// Angular acceleration of `self` in `other`: the time derivative of the angular velocity.
    pub fn ang_acc_in(self, other: ReferenceFrame) -> Result<Vector, UnrelatedFrames> {
        self.ang_vel_in(other)?.dt(other)
    }
}

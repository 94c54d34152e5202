//! Vectors with components in one or more reference frames.
//!
//! A vector is a sum of parts, each a frame and three components in that frame's basis. Parts are
//! kept per frame (sorted by frame id), so expressions stay close to how the model wrote them and
//! are only converted between frames when an operation needs it.

use crate::arena::Expr;
use crate::frame::{mat_vec, ReferenceFrame, UnrelatedFrames};
use std::ops::{Add, Mul, Neg, Sub};

/// A vector: a sum of `(frame, components)` parts.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Vector {
    parts: Vec<(ReferenceFrame, [Expr; 3])>,
}

/// Cross product of component triples in one basis.
pub(crate) fn cross3(a: &[Expr; 3], b: &[Expr; 3]) -> [Expr; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot3(a: &[Expr; 3], b: &[Expr; 3]) -> Expr {
    Expr::sum((0..3).map(|i| a[i] * b[i]))
}

impl Vector {
    /// The zero vector.
    pub fn zero() -> Vector {
        Vector::default()
    }

    /// `c[0] f_1 + c[1] f_2 + c[2] f_3`.
    pub fn from_components(frame: ReferenceFrame, c: [Expr; 3]) -> Vector {
        Vector { parts: vec![(frame, c)] }.normalized_parts()
    }

    /// Merge parts of the same frame and drop zero parts.
    fn normalized_parts(mut self) -> Vector {
        self.parts.sort_by_key(|p| p.0);
        let mut out: Vec<(ReferenceFrame, [Expr; 3])> = Vec::with_capacity(self.parts.len());
        for (f, c) in self.parts {
            match out.last_mut() {
                Some(last) if last.0 == f => last.1 = [0, 1, 2].map(|i| last.1[i] + c[i]),
                _ => out.push((f, c)),
            }
        }
        out.retain(|(_, c)| c.iter().any(|x| !x.is_zero()));
        Vector { parts: out }
    }

    /// The parts of this vector.
    pub fn parts(&self) -> &[(ReferenceFrame, [Expr; 3])] {
        &self.parts
    }

    /// True when every component is structurally zero.
    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }

    /// The components in `frame`, assuming the vector is already expressed there only
    /// (use [`Vector::express`] first); zero if it has no part there.
    pub fn components(&self, frame: ReferenceFrame) -> [Expr; 3] {
        match self.parts.iter().find(|p| p.0 == frame) {
            Some(p) if self.parts.len() == 1 => p.1,
            None if self.parts.is_empty() => [Expr::zero(); 3],
            _ => panic!("vector has parts in other frames: express it in `{}` first", frame.name()),
        }
    }

    /// The same vector with all components in `frame`.
    pub fn express(&self, frame: ReferenceFrame) -> Result<Vector, UnrelatedFrames> {
        let mut total = [Expr::zero(); 3];
        for (f, c) in &self.parts {
            let c = if *f == frame { *c } else { mat_vec(&frame.dcm(*f)?, c) };
            total = [0, 1, 2].map(|i| total[i] + c[i]);
        }
        Ok(Vector::from_components(frame, total))
    }

    /// Components of `self` in `frame` as a triple (any frames allowed).
    pub fn to_matrix(&self, frame: ReferenceFrame) -> Result<[Expr; 3], UnrelatedFrames> {
        Ok(self.express(frame)?.components(frame))
    }

    /// Dot product. Each pair of parts meets in the shallower of its two frames (the one closer to
    /// the root of the frame tree), which keeps rotation angles of deeper frames out of the result.
    pub fn dot(&self, other: &Vector) -> Result<Expr, UnrelatedFrames> {
        let mut terms = Vec::new();
        for (f, a) in &self.parts {
            for (g, b) in &other.parts {
                let (_, a, b) = meet(*f, a, *g, b)?;
                terms.push(dot3(&a, &b));
            }
        }
        Ok(Expr::sum(terms))
    }

    /// Cross product; each pair of parts is computed in the shallower of its two frames.
    pub fn cross(&self, other: &Vector) -> Result<Vector, UnrelatedFrames> {
        let mut parts = Vec::new();
        for (f, a) in &self.parts {
            for (g, b) in &other.parts {
                let (x, a, b) = meet(*f, a, *g, b)?;
                parts.push((x, cross3(&a, &b)));
            }
        }
        Ok(Vector { parts }.normalized_parts())
    }

    /// Time derivative as seen in `frame`: each part's components are differentiated and the
    /// rotation of its own frame relative to `frame` is added (`d/dt v + w x v`).
    pub fn dt(&self, frame: ReferenceFrame) -> Result<Vector, UnrelatedFrames> {
        let mut out = Vector::zero();
        for (f, c) in &self.parts {
            let part = Vector::from_components(*f, c.map(|x| x.dt()));
            out = out + part;
            if *f != frame {
                let w = f.ang_vel_in(frame)?;
                out = out + w.cross(&Vector::from_components(*f, *c))?;
            }
        }
        Ok(out)
    }

    /// Apply `g` to every component.
    pub fn map(&self, mut g: impl FnMut(Expr) -> Expr) -> Vector {
        Vector { parts: self.parts.iter().map(|(f, c)| (*f, c.map(&mut g))).collect() }.normalized_parts()
    }

    /// Partial derivative of every component with respect to the symbol `s`.
    pub fn diff(&self, s: Expr) -> Vector {
        self.map(|x| x.diff(s))
    }

    /// Substitute in every component.
    pub fn subs(&self, sub: &mut crate::Substitution) -> Vector {
        self.map(|x| sub.apply(x))
    }

    /// Euclidean length `sqrt(v . v)`.
    pub fn magnitude(&self) -> Result<Expr, UnrelatedFrames> {
        Ok(self.dot(self)?.sqrt())
    }

    /// The unit vector along `self`.
    pub fn normalize(&self) -> Result<Vector, UnrelatedFrames> {
        let m = self.magnitude()?;
        Ok(self.map(|x| x / m))
    }
}

/// Bring two parts into a common frame: the shallower one (ties go to the first).
fn meet(
    f: ReferenceFrame,
    a: &[Expr; 3],
    g: ReferenceFrame,
    b: &[Expr; 3],
) -> Result<(ReferenceFrame, [Expr; 3], [Expr; 3]), UnrelatedFrames> {
    if f == g {
        Ok((f, *a, *b))
    } else if g.depth() < f.depth() {
        let m = g.dcm(f).map_err(|_| UnrelatedFrames(f.name(), g.name()))?;
        Ok((g, mat_vec(&m, a), *b))
    } else {
        Ok((f, *a, mat_vec(&f.dcm(g)?, b)))
    }
}

impl Add for Vector {
    type Output = Vector;
    fn add(mut self, o: Vector) -> Vector {
        self.parts.extend(o.parts);
        self.normalized_parts()
    }
}

impl Sub for Vector {
    type Output = Vector;
    fn sub(self, o: Vector) -> Vector {
        self + (-o)
    }
}

impl Neg for Vector {
    type Output = Vector;
    fn neg(self) -> Vector {
        self.map(|x| -x)
    }
}

impl Mul<Expr> for Vector {
    type Output = Vector;
    fn mul(self, s: Expr) -> Vector {
        self.map(|x| x * s)
    }
}

impl Mul<Vector> for Expr {
    type Output = Vector;
    fn mul(self, v: Vector) -> Vector {
        v.map(|x| self * x)
    }
}

impl Mul<Vector> for f64 {
    type Output = Vector;
    fn mul(self, v: Vector) -> Vector {
        Expr::float(self) * v
    }
}

impl Mul<Vector> for i32 {
    type Output = Vector;
    fn mul(self, v: Vector) -> Vector {
        Expr::from(self) * v
    }
}

impl std::iter::Sum for Vector {
    fn sum<I: Iterator<Item = Vector>>(iter: I) -> Vector {
        Vector { parts: iter.flat_map(|v| v.parts).collect() }.normalized_parts()
    }
}

//! The operator's loops as algebra on the plant's frequency responses, and as one state-space
//! closed loop for its eigenvalues and for simulation.
//!
//! Closing the loops inner to outer is a chain of single-input closures: with `h` the responses
//! from a loop's command to the five signals (its inner loops closed), closing loop `j` with gain
//! `k` gives `k h / (1 + k h_j)`. HumanControl's Simulink model computes the same transfer
//! functions by `linmod` on switched configurations of one block diagram.

use kane_runtime::{Complex, DMatrix, DVector};

use super::plant::Plant;
use super::{Gains, Input, Loop};

/// The handling quality metric's filter, `400 / (s^2 + 40 s + 400)` (HumanControl's
/// `handlingFilterNum`, `handlingFilterDen`): a second-order low pass at 20 rad/s.
pub const HQM_FILTER: (f64, f64) = (20.0, 1.0);

/// The neuromuscular filter's natural frequency (rad/s) and damping ratio (HumanControl's).
pub const NEUROMUSCULAR: (f64, f64) = (30.0, 0.707);

/// The path filter the lateral command passes through, `2.4^2 / (s^2 + 4.8 s + 2.4^2)`.
pub const PATH_FILTER: (f64, f64) = (2.4, 1.0);

/// `w^2 / (s^2 + 2 z w s + w^2)` at `s`.
pub fn second_order(s: Complex<f64>, (w, z): (f64, f64)) -> Complex<f64> {
    Complex::new(w * w, 0.0) / (s * s + s * (2.0 * z * w) + w * w)
}

/// A human operator: the input it applies, its gains and its neuromuscular filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Operator {
    /// The torque the operator applies.
    pub input: Input,
    /// kDelta, kPhiDot, kPhi, kPsi, kY.
    pub gains: Gains,
    /// The neuromuscular filter's natural frequency (rad/s) and damping ratio.
    pub neuromuscular: (f64, f64),
}

impl Operator {
    /// The responses from the command of loop `lp` to the five signals at frequency `w`, with every
    /// loop inside `lp` closed and `lp` itself closed when `closed` (else its open loop: the
    /// response of its own signal is then the loop transfer function). `p` are the plant's
    /// responses from its input torque at `w`.
    pub fn responses(&self, p: [Complex<f64>; 5], w: f64, lp: Loop, closed: bool) -> [Complex<f64>; 5] {
        let nm = second_order(Complex::new(0.0, w), self.neuromuscular);
        let mut h = p.map(|x| x * nm);
        for &j in &Loop::ALL[..=lp.index()] {
            let k = self.gains[j.index()];
            let fed = self.input.loops().contains(&j) && (j != lp || closed);
            let scale = if fed { k / (1.0 + k * h[j.index()]) } else { Complex::new(k, 0.0) };
            h = h.map(|x| x * scale);
        }
        h
    }

    /// Every loop's open-loop transfer function at `w` in one pass (in [`Loop::ALL`]'s order; a
    /// loop the input does not close has none: zero).
    pub fn open_loops(&self, p: [Complex<f64>; 5], w: f64) -> [Complex<f64>; 5] {
        let nm = second_order(Complex::new(0.0, w), self.neuromuscular);
        let mut h = p.map(|x| x * nm);
        let mut open = [Complex::new(0.0, 0.0); 5];
        for j in Loop::ALL {
            let k = self.gains[j.index()];
            let l = h[j.index()] * k;
            let fed = self.input.loops().contains(&j);
            if fed {
                open[j.index()] = l;
            }
            let scale = if fed { k / (1.0 + l) } else { Complex::new(k, 0.0) };
            h = h.map(|x| x * scale);
        }
        open
    }

    /// The open-loop transfer function of loop `lp` at `w` (its gain included).
    pub fn open_loop(&self, p: [Complex<f64>; 5], w: f64, lp: Loop) -> Complex<f64> {
        self.responses(p, w, lp, false)[lp.index()]
    }

    /// The closed-loop transfer function of loop `lp` at `w`: from its command to its signal.
    pub fn closed_loop(&self, p: [Complex<f64>; 5], w: f64, lp: Loop) -> Complex<f64> {
        self.responses(p, w, lp, true)[lp.index()]
    }

    /// The control law with the loops up to `lp` closed and the command entering at `lp`:
    /// `v = alpha r - beta . signals`, `v` the neuromuscular filter's input.
    pub fn control_law(&self, lp: Loop) -> (f64, [f64; 5]) {
        let (mut alpha, mut beta) = (1.0, [0.0; 5]);
        for &j in Loop::ALL[..=lp.index()].iter().rev() {
            let k = self.gains[j.index()];
            alpha *= k;
            beta = beta.map(|b| b * k);
            if self.input.loops().contains(&j) {
                beta[j.index()] += k;
            }
        }
        (alpha, beta)
    }

    /// The closed loop in state space with the loops up to `lp` closed and the command entering at
    /// `lp`: states the plant's, then the neuromuscular filter's two (`T = w^2 n1`).
    pub fn state_space(&self, plant: &Plant, lp: Loop) -> (DMatrix<f64>, DVector<f64>) {
        let n = plant.len();
        let (w, z) = self.neuromuscular;
        let (alpha, beta) = self.control_law(lp);
        let mut a = DMatrix::zeros(n + 2, n + 2);
        a.view_mut((0, 0), (n, n)).copy_from(&plant.a);
        for i in 0..n {
            a[(i, n)] = plant.b[i] * w * w;
        }
        a[(n, n + 1)] = 1.0;
        a[(n + 1, n)] = -w * w;
        a[(n + 1, n + 1)] = -2.0 * z * w;
        for (k, &b) in beta.iter().enumerate() {
            for j in 0..n {
                a[(n + 1, j)] -= b * plant.signals[(k, j)];
            }
        }
        let mut b = DVector::zeros(n + 2);
        b[n + 1] = alpha;
        (a, b)
    }
}

/// The handling quality metric: the operator's roll loop closed (its inner loops too), a command
/// `phi_c` through the metric's filter, and as output the signal HumanControl's model takes at
/// `1/kPhi` times the roll-rate loop's error path: `-(phiDot + delta / kPhiDot) / kPhi` for a steer
/// torque, `-phiDot / kPhi` for a roll torque. Its magnitude's peak over frequency predicts how hard
/// the bicycle is to ride (Hess's: below about 5, good handling).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hqm {
    /// The operator the metric is taken with (for a roll torque, HumanControl moves the roll
    /// loop's crossover to 2 rad/s for the metric: `kPhi` is that gain).
    pub operator: Operator,
}

impl Hqm {
    /// The metric's transfer function at `w`, from the plant's responses `p` there.
    pub fn at(&self, p: [Complex<f64>; 5], w: f64) -> Complex<f64> {
        let op = &self.operator;
        let h = op.responses(p, w, Loop::Phi, true);
        let [_, k_phi_dot, k_phi, _, _] = op.gains;
        let mut signal = h[Loop::PhiDot.index()];
        if op.input == Input::Steer {
            signal += h[Loop::Delta.index()] / k_phi_dot;
        }
        -signal / k_phi * second_order(Complex::new(0.0, w), HQM_FILTER)
    }
}

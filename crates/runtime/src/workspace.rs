//! Preallocated buffers for one model, so the hot path (configuration solve, dependent speeds, state
//! derivative) never touches the heap.

use crate::configuration::NewtonOptions;
use crate::lu::Lu;
use crate::model::{Model, ModelInfo};
use crate::RuntimeError;

/// Scratch space sized for one model: create it once with [`Workspace::new`] and pass it to every call.
///
/// It holds the model's matrices (row-major, as the model writes them), the LU factorisations of the
/// holonomic Jacobian block, the dependent-speed block and the reduced mass matrix, and the latest
/// accelerations and multipliers. Nothing in it carries meaning between calls except as a buffer.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Settings of the Newton iteration used by [`solve_configuration`](crate::solve_configuration).
    pub newton: NewtonOptions,
    pub(crate) info: &'static ModelInfo,
    pub(crate) fh: Vec<f64>,
    pub(crate) jh: Vec<f64>,
    pub(crate) q_trial: Vec<f64>,
    pub(crate) step: Vec<f64>,
    pub(crate) lu_h: Lu,
    pub(crate) bmat: Vec<f64>,
    pub(crate) lu_c: Lu,
    pub(crate) mass: Vec<f64>,
    pub(crate) forcing: Vec<f64>,
    pub(crate) bias: Vec<f64>,
    pub(crate) rhs: Vec<f64>,
    pub(crate) x: Vec<f64>,
    /// Indices of the independent speeds.
    pub(crate) independent: Vec<usize>,
    /// `C = -B_d^-1 B_i` (nc x ni) and `c0 = -B_d^-1 b`.
    pub(crate) cmat: Vec<f64>,
    pub(crate) c0: Vec<f64>,
    /// `M T` (nu x ni), a column buffer (nu), the reduced system's LU and right-hand side (ni).
    pub(crate) mt: Vec<f64>,
    pub(crate) column: Vec<f64>,
    pub(crate) lu_r: Lu,
    pub(crate) fr: Vec<f64>,
    /// The saddle-point matrix `[[M, -B^T], [B, 0]]`, the fallback where `B_d` is ill-conditioned.
    pub(crate) lu_s: Lu,
    /// The latest accelerations (nu) and multipliers (nc).
    pub(crate) acc: Vec<f64>,
    pub(crate) lam: Vec<f64>,
    /// Whether the latest accelerations came from the elimination through `B_d` (whose factors,
    /// `C` and the reduced mass matrix's LU are then in the buffers) rather than the saddle point.
    pub(crate) eliminated: bool,
}

impl Workspace {
    /// Buffers sized for `model`, with default Newton settings.
    pub fn new<M: Model + ?Sized>(model: &M) -> Self {
        let info = model.info();
        let (nq, nu, nc, nh) = (info.nq(), info.nu(), info.nc(), info.nh());
        Workspace {
            newton: NewtonOptions::default(),
            info,
            fh: vec![0.0; nh],
            jh: vec![0.0; nh * nq],
            q_trial: vec![0.0; nq],
            step: vec![0.0; nh],
            lu_h: Lu::new(nh),
            bmat: vec![0.0; nc * nu],
            lu_c: Lu::new(nc),
            mass: vec![0.0; nu * nu],
            forcing: vec![0.0; nu],
            bias: vec![0.0; nc],
            rhs: vec![0.0; nu + nc],
            x: vec![0.0; nq + nu],
            independent: info.independent_speeds(),
            cmat: vec![0.0; nc * (nu - nc)],
            c0: vec![0.0; nc],
            mt: vec![0.0; nu * (nu - nc)],
            column: vec![0.0; nu],
            lu_r: Lu::new(nu - nc),
            fr: vec![0.0; nu - nc],
            lu_s: Lu::new(nu + nc),
            acc: vec![0.0; nu],
            lam: vec![0.0; nc],
            eliminated: false,
        }
    }

    /// Fails unless this workspace was built for a model with `info`'s sizes.
    pub(crate) fn check(&self, info: &ModelInfo) -> Result<(), RuntimeError> {
        let me = self.info;
        let same = (me.nq(), me.nu(), me.nc(), me.nh()) == (info.nq(), info.nu(), info.nc(), info.nh());
        if same {
            Ok(())
        } else {
            Err(RuntimeError::InvalidArgument(format!(
                "workspace was built for model `{}`, not `{}`",
                me.name, info.name
            )))
        }
    }
}

/// Names of the given variables.
pub(crate) fn names(vars: &[crate::Var], indices: &[usize]) -> Vec<String> {
    indices.iter().map(|&i| vars[i].name.to_string()).collect()
}

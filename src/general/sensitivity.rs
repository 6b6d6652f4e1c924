//! Sensitivities of a general finger's stable grasps to its design values (issue 12, item 5, for
//! the general fingers of issue 9): dY/dp and d(holding force)/dp for every numeric path of the
//! design file (`L0`, `Robj`, `tendon.force`, `fourbar.a`, `phalanx.2.length`, ...).
//!
//! **Position.** A grasp is a root w = (θ, Y, λ, μ) of its active set's KKT system
//!
//! r(w, p) = [∇V(θ) - Σc λc ∇gc(θ, Y) - Σj μj ej ; gc(θ, Y) ; bj(θ)] = 0,
//!
//! with gc the gaps of the touching candidates (GENERAL.md, "Equilibria"; λc the contact forces,
//! N), bj the active bounds (θj,max - θj or θj - θj,min; μj their reactions, N·mm) and ej = ∇bj,
//! the convention of [`crate::general::equilibria`]. By the implicit function theorem
//! dw/dp = -(∂r/∂w)⁻¹ ∂r/∂p; ∂r/∂w = [[∇²V - Σ λc ∇²gc, -Jᵀ], [J, 0]] is exact (num-dual, the
//! model's [`gap_jet`] and joint torques). The model ([`crate::general::model`]) is generic over
//! num-dual in the configuration but holds the design's values as `f64`, so ∂r/∂p, the partial
//! derivative of the residual at the fixed configuration w, is a fourth-order central difference
//! (Richardson's extrapolation of two central differences, step 1e-3 of the value): exact up to
//! rounding where r is a polynomial of degree <= 4 in p (the tendon force, pulleys, springs, rest
//! angles, the linkage's torque, Robj, the bounds), within about 1e-10 relative elsewhere. It is
//! never a difference of re-solved equilibria.
//!
//! **Holding force.** The largest resisting force along the grasp's branch
//! ([`crate::general::quality::holding_force`]). At a smooth interior peak Y* (dF/dY = 0, the
//! same active set on both sides) the envelope theorem gives dFmax/dp = ∂F/∂p at Y*, with the
//! object held at Y* and the finger relaxed: the finger's KKT system with Y fixed (r without its
//! Y row and column) gives d(θ, λ, μ)/dp, and the force F = ∂L/∂Y = -Σ λc ∂gc/∂Y (the Y row of
//! r) moves by dF/dp = ∂rY/∂p + ∂rY/∂w dw/dp. Where the active set switches at the peak (a
//! kink) the peak is the force at the switch point w*(p): the larger set's KKT rows without
//! the object's row (Y is an unknown there, its row's residual the force) and one switch
//! condition (`SwitchCondition`: the multiplier of the constraint that joins or leaves is
//! zero; or, where a contact passes from a profile to its end corner, the object lies on the
//! profile's normal at the corner), a square system differentiated by the implicit function
//! theorem, dFmax/dp = ∂rY/∂p + ∂rY/∂w dw*/dp. The force is continuous at the switch, so either
//! side's one-sided form gives the same number (a unit test checks it). A branch that ends at a
//! snap where a bound's reaction vanishes is the same switch. Where the peak is otherwise not
//! smooth (the branch ends there: the contact lost, the palm, another snap; two constraints
//! switch at once) the direction reports `null` and the reason.
//!
//! Left out: the torque tables' points (their values are not differentiated: `skipped`), the
//! four-bar's `branch` (a discrete choice), the radius of a straight phalanx (infinite) and bounds
//! the design does not have.
//!
//! Units: dY/dp in mm per unit of p (mm/mm, mm/rad, mm/N, mm/(N·mm/rad), mm/(N·mm)); dF/dp in N
//! per unit.

use nalgebra::{DMatrix, DVector};
use serde_json::{Map, Value as Json};

use crate::analyses::sensitivity::sensitivity_json;
use crate::error::{Error, Result};
use crate::general::design::{Actuation, GeneralDesign, Profile};
use crate::general::equilibria::{BoundKind, GeneralEquilibrium, torques};
use crate::general::model::{Candidate, chain, corner_point, gap_jet, rot};
use crate::general::pullout::{Active, Stop as RelaxStop, relax};
use crate::general::quality::{
    Direction, GeneralWalk, Holding, Peak, Stop, holding_of, is_stable_grasp, walk,
};

/// One value of a phalanx that a path `phalanx.N.KEY` addresses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhalanxKey {
    /// `length`: Li (mm).
    Length,
    /// `pulley`: ri (mm), tendon only.
    Pulley,
    /// `thickness`: di (mm).
    Thickness,
    /// `radius`: Ri of an arc profile (mm).
    Radius,
    /// `min`: θi,min (rad).
    Min,
    /// `max`: θi,max (rad).
    Max,
    /// `stiffness`: Ki (N·mm/rad).
    Stiffness,
    /// `rest`: θi0 (rad).
    Rest,
}

impl PhalanxKey {
    const ALL: [PhalanxKey; 8] = [
        PhalanxKey::Length,
        PhalanxKey::Pulley,
        PhalanxKey::Thickness,
        PhalanxKey::Radius,
        PhalanxKey::Min,
        PhalanxKey::Max,
        PhalanxKey::Stiffness,
        PhalanxKey::Rest,
    ];

    fn name(self) -> &'static str {
        match self {
            PhalanxKey::Length => "length",
            PhalanxKey::Pulley => "pulley",
            PhalanxKey::Thickness => "thickness",
            PhalanxKey::Radius => "radius",
            PhalanxKey::Min => "min",
            PhalanxKey::Max => "max",
            PhalanxKey::Stiffness => "stiffness",
            PhalanxKey::Rest => "rest",
        }
    }
}

/// One numeric value of the four-bar, `fourbar.KEY`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FourBarKey {
    /// `a`: the input link (mm).
    A,
    /// `b`: the coupler (mm).
    B,
    /// `c`: the pin's distance from J2 (mm).
    C,
    /// `psi`: the pin's angle (rad).
    Psi,
    /// `torque`: Ta (N·mm).
    Torque,
}

impl FourBarKey {
    const ALL: [FourBarKey; 5] = [
        FourBarKey::A,
        FourBarKey::B,
        FourBarKey::C,
        FourBarKey::Psi,
        FourBarKey::Torque,
    ];

    fn name(self) -> &'static str {
        match self {
            FourBarKey::A => "a",
            FourBarKey::B => "b",
            FourBarKey::C => "c",
            FourBarKey::Psi => "psi",
            FourBarKey::Torque => "torque",
        }
    }
}

/// A numeric value of a general design, addressed by its path in the design file (as `--set`
/// writes it, [`crate::general::design::RawGeneral::apply_setting`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignPath {
    /// `L0` (mm).
    L0,
    /// `Robj` (mm).
    Robj,
    /// `tendon.force`: Fa (N).
    TendonForce,
    /// `fourbar.KEY`.
    FourBar(FourBarKey),
    /// `phalanx.N.KEY`, the phalanx 0-based here (N = index + 1 in the path).
    Phalanx(usize, PhalanxKey),
}

impl std::fmt::Display for DesignPath {
    fn fmt(&self, w: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DesignPath::L0 => write!(w, "L0"),
            DesignPath::Robj => write!(w, "Robj"),
            DesignPath::TendonForce => write!(w, "tendon.force"),
            DesignPath::FourBar(k) => write!(w, "fourbar.{}", k.name()),
            DesignPath::Phalanx(i, k) => write!(w, "phalanx.{}.{}", i + 1, k.name()),
        }
    }
}

impl DesignPath {
    /// Every path a design of this shape could have (applicable or not), in the JSON order:
    /// `L0`, `Robj`, the actuation's, then each phalanx's.
    pub fn all(f: &GeneralDesign) -> Vec<DesignPath> {
        let mut out = vec![DesignPath::L0, DesignPath::Robj];
        match &f.actuation {
            Actuation::Tendon { .. } => out.push(DesignPath::TendonForce),
            Actuation::FourBar(_) => out.extend(FourBarKey::ALL.map(DesignPath::FourBar)),
            Actuation::Tables(_) => {}
        }
        for i in 0..f.m() {
            for k in PhalanxKey::ALL {
                if k == PhalanxKey::Pulley && !matches!(f.actuation, Actuation::Tendon { .. }) {
                    continue;
                }
                out.push(DesignPath::Phalanx(i, k));
            }
        }
        out
    }

    /// Why this path has no derivative in `f`, `None` when it has one.
    pub fn not_applicable(self, f: &GeneralDesign) -> Option<&'static str> {
        match self {
            DesignPath::Phalanx(i, PhalanxKey::Radius)
                if matches!(f.phalanges[i].profile, Profile::Straight) =>
            {
                Some("a straight profile: the radius is infinite")
            }
            DesignPath::Phalanx(i, PhalanxKey::Min) if f.phalanges[i].min.is_none() => {
                Some("no lower bound")
            }
            DesignPath::Phalanx(i, PhalanxKey::Max) if f.phalanges[i].max.is_none() => {
                Some("no upper bound")
            }
            _ => None,
        }
    }

    /// The paths of `f` with a derivative, and those left out with the reason (the torque
    /// tables' points and the four-bar's branch among them).
    pub fn split(f: &GeneralDesign) -> (Vec<DesignPath>, Vec<(String, &'static str)>) {
        let mut skipped = Vec::new();
        let mut paths = Vec::new();
        for p in DesignPath::all(f) {
            match p.not_applicable(f) {
                Some(why) => skipped.push((p.to_string(), why)),
                None => paths.push(p),
            }
        }
        match &f.actuation {
            Actuation::FourBar(_) => skipped.push((
                "fourbar.branch".to_string(),
                "a discrete choice of assembly, not a number to vary",
            )),
            Actuation::Tables(_) => {
                for i in 0..f.m() {
                    skipped.push((
                        format!("phalanx.{}.torque", i + 1),
                        "the torque table's points are not differentiated",
                    ));
                }
            }
            Actuation::Tendon { .. } => {}
        }
        (paths, skipped)
    }

    /// Read a path as `--set` writes it and check that `f` has it with a value to vary; the
    /// error names `option`, the argument `text` and the design's paths.
    pub fn parse(f: &GeneralDesign, option: &str, name: &str, text: &str) -> Result<DesignPath> {
        let all = DesignPath::all(f);
        let bad = |reason: String| Error::InvalidOption {
            option: option.to_string(),
            value: text.to_string(),
            reason,
        };
        let Some(p) = all.iter().copied().find(|p| p.to_string() == name.trim()) else {
            let known: Vec<String> = all
                .iter()
                .filter(|p| p.not_applicable(f).is_none())
                .map(DesignPath::to_string)
                .collect();
            return Err(bad(format!(
                "`{}` is not a numeric path of this design (known: {})",
                name.trim(),
                known.join(", ")
            )));
        };
        if let Some(why) = p.not_applicable(f) {
            return Err(bad(format!("cannot vary {p}: {why}")));
        }
        Ok(p)
    }

    /// The value's unit: mm, rad, N·mm/rad, N or N·mm.
    pub fn unit(self) -> &'static str {
        match self {
            DesignPath::TendonForce => "N",
            DesignPath::FourBar(FourBarKey::Psi) => "rad",
            DesignPath::FourBar(FourBarKey::Torque) => "N·mm",
            DesignPath::Phalanx(_, PhalanxKey::Min | PhalanxKey::Max | PhalanxKey::Rest) => "rad",
            DesignPath::Phalanx(_, PhalanxKey::Stiffness) => "N·mm/rad",
            _ => "mm",
        }
    }

    fn slot(self, f: &mut GeneralDesign) -> Option<&mut f64> {
        match self {
            DesignPath::L0 => Some(&mut f.l0),
            DesignPath::Robj => Some(&mut f.robj),
            DesignPath::TendonForce => match &mut f.actuation {
                Actuation::Tendon { force, .. } => Some(force),
                _ => None,
            },
            DesignPath::FourBar(k) => match &mut f.actuation {
                Actuation::FourBar(fb) => Some(match k {
                    FourBarKey::A => &mut fb.a,
                    FourBarKey::B => &mut fb.b,
                    FourBarKey::C => &mut fb.c,
                    FourBarKey::Psi => &mut fb.psi,
                    FourBarKey::Torque => &mut fb.torque,
                }),
                _ => None,
            },
            DesignPath::Phalanx(i, PhalanxKey::Pulley) => match &mut f.actuation {
                Actuation::Tendon { pulleys, .. } => pulleys.get_mut(i),
                _ => None,
            },
            DesignPath::Phalanx(i, k) => {
                let p = f.phalanges.get_mut(i)?;
                match k {
                    PhalanxKey::Length => Some(&mut p.length),
                    PhalanxKey::Thickness => Some(&mut p.thickness),
                    PhalanxKey::Radius => match &mut p.profile {
                        Profile::Arc { radius } => Some(radius),
                        Profile::Straight => None,
                    },
                    PhalanxKey::Min => p.min.as_mut(),
                    PhalanxKey::Max => p.max.as_mut(),
                    PhalanxKey::Stiffness => Some(&mut p.stiffness),
                    PhalanxKey::Rest => Some(&mut p.rest),
                    PhalanxKey::Pulley => None,
                }
            }
        }
    }

    /// The value in `f`, `None` where it has none.
    pub fn value(self, f: &GeneralDesign) -> Option<f64> {
        let mut g = f.clone();
        self.slot(&mut g).map(|v| *v)
    }

    /// `f` with this value set to `v`, unchecked (a step of a derivative may leave the checked
    /// domain, e.g. a spring of stiffness -1e-3: the energy is the same formula there).
    pub fn with(self, f: &GeneralDesign, v: f64) -> Option<GeneralDesign> {
        let mut g = f.clone();
        *self.slot(&mut g)? = v;
        Some(g)
    }
}

// ---- the KKT system ---------------------------------------------------------------------------

/// An active set: the touching candidates and the joints on a bound.
#[derive(Debug, Clone, PartialEq)]
pub struct Kkt {
    /// The touching candidates.
    pub contacts: Vec<Candidate>,
    /// The joints (0-based) on a bound.
    pub limits: Vec<(usize, BoundKind)>,
}

impl Kkt {
    /// The active set of an equilibrium.
    pub fn of(e: &GeneralEquilibrium) -> Kkt {
        Kkt {
            contacts: e.contacts.iter().map(|c| c.candidate).collect(),
            limits: e.limits.iter().map(|l| (l.joint, l.bound)).collect(),
        }
    }

    fn of_active(active: &[(Active, f64)]) -> Kkt {
        let mut k = Kkt {
            contacts: Vec::new(),
            limits: Vec::new(),
        };
        for (a, _) in active {
            match *a {
                Active::Contact(c) => k.contacts.push(c),
                Active::Bound(j, b) => k.limits.push((j, b)),
            }
        }
        k
    }

    fn same(&self, other: &Kkt) -> bool {
        let mut a = (self.contacts.clone(), self.limits.clone());
        let mut b = (other.contacts.clone(), other.limits.clone());
        a.0.sort();
        b.0.sort();
        a.1.sort_by_key(|l| (l.0, l.1 == BoundKind::Max));
        b.1.sort_by_key(|l| (l.0, l.1 == BoundKind::Max));
        a == b
    }

    fn constraints(&self) -> usize {
        self.contacts.len() + self.limits.len()
    }

    /// The residual r (M + 1 stationarity rows in (θ, Y), then one per contact, then one per
    /// bound) and, with `jacobian`, ∂r/∂w in w = (θ, Y, λ, μ), at the configuration `w`.
    fn evaluate(
        &self,
        f: &GeneralDesign,
        w: &DVector<f64>,
        jacobian: bool,
    ) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let m = f.m();
        let n = m + 1;
        let nc = self.contacts.len();
        let size = n + self.constraints();
        let theta: Vec<f64> = w.as_slice()[..m].to_vec();
        let y = w[m];
        let (tau, curv) = torques(f, &theta)?;
        let mut r = DVector::zeros(size);
        let mut k = DMatrix::zeros(if jacobian { size } else { 0 }, size);
        for j in 0..m {
            r[j] = tau[j];
            if jacobian {
                k[(j, j)] = curv[j];
            }
        }
        // The model's coordinates are (θ, X, Y): X (index m) is left out, the object on the
        // line of symmetry.
        let pick = |a: usize| if a < m { a } else { a + 1 };
        for (c, &cand) in self.contacts.iter().enumerate() {
            let (g, grad, hess) = gap_jet(f, cand, &theta, 0.0, y)?;
            let lambda = w[n + c];
            for a in 0..n {
                r[a] -= lambda * grad[pick(a)];
                if jacobian {
                    for b in 0..n {
                        k[(a, b)] -= lambda * hess[(pick(a), pick(b))];
                    }
                    k[(a, n + c)] = -grad[pick(a)];
                    k[(n + c, a)] = grad[pick(a)];
                }
            }
            r[n + c] = g;
        }
        for (l, &(j, bound)) in self.limits.iter().enumerate() {
            let row = n + nc + l;
            let p = &f.phalanges[j];
            let (value, e) = match bound {
                BoundKind::Max => (p.max? - theta[j], -1.0),
                BoundKind::Min => (theta[j] - p.min?, 1.0),
            };
            let mu = w[row];
            r[j] -= mu * e;
            r[row] = value;
            if jacobian {
                k[(j, row)] = -e;
                k[(row, j)] = e;
            }
        }
        r.iter().all(|x| x.is_finite()).then_some((r, k))
    }

    /// ∂r/∂p at the fixed configuration `w`: Richardson's extrapolation of central differences
    /// of steps h and h/2 (error O(h⁴)), h = 1e-3 max(|p|, 1).
    fn residual_partial(
        &self,
        f: &GeneralDesign,
        w: &DVector<f64>,
        path: DesignPath,
    ) -> Option<DVector<f64>> {
        let p0 = path.value(f)?;
        let h = 1e-3 * p0.abs().max(1.0);
        let r = |dp: f64| -> Option<DVector<f64>> {
            let g = path.with(f, p0 + dp)?;
            self.evaluate(&g, w, false).map(|(r, _)| r)
        };
        let central = |h: f64| -> Option<DVector<f64>> { Some((r(h)? - r(-h)?) / (2.0 * h)) };
        let (d1, d2) = (central(h)?, central(0.5 * h)?);
        Some((d2 * 4.0 - d1) / 3.0)
    }
}

/// Indices of w kept when the object is held at a fixed Y (every one but Y's).
fn without_y(m: usize, size: usize) -> Vec<usize> {
    (0..size).filter(|&i| i != m).collect()
}

/// The KKT point near `w` by Newton steps on r = 0 over the indices `free` (the others fixed),
/// the multipliers first set by least squares from the stationarity rows; `None` if Newton does
/// not converge.
fn refine(f: &GeneralDesign, set: &Kkt, w: &DVector<f64>, free: &[usize]) -> Option<DVector<f64>> {
    let mut w = w.clone();
    let n = f.m() + 1;
    let size = w.len();
    // The multipliers from the stationarity rows (least squares: the rows of `free`).
    let (r, k) = set.evaluate(f, &w, true)?;
    let rows: Vec<usize> = free.iter().copied().filter(|&i| i < n).collect();
    if set.constraints() > 0 {
        // r is linear in the multipliers: r_row(λ) = r_row + Σ k(row, col) (λ_col - w_col) = 0.
        let cols: Vec<usize> = (n..size).collect();
        let a = k.select_rows(&rows).select_columns(&cols);
        let b = DVector::from_iterator(
            rows.len(),
            rows.iter()
                .map(|&row| cols.iter().map(|&c| k[(row, c)] * w[c]).sum::<f64>() - r[row]),
        );
        let lam = a.svd(true, true).solve(&b, 1e-14).ok()?;
        for (ci, &col) in cols.iter().enumerate() {
            w[col] = lam[ci];
        }
    }
    for _ in 0..20 {
        let (r, k) = set.evaluate(f, &w, true)?;
        let kk = k.select_rows(free).select_columns(free);
        let rr = DVector::from_iterator(free.len(), free.iter().map(|&i| r[i]));
        let step = kk.lu().solve(&rr)?;
        for (s, &i) in step.iter().zip(free) {
            w[i] -= s;
        }
        let small = step
            .iter()
            .zip(free)
            .all(|(s, &i)| s.abs() <= 1e-13 * (1.0 + w[i].abs()));
        if small {
            break;
        }
    }
    let (r, _) = set.evaluate(f, &w, false)?;
    let worst = free.iter().map(|&i| r[i].abs()).fold(0.0, f64::max);
    (worst <= 1e-7 * (1.0 + f.robj)).then_some(w)
}

/// d w[free]/dp by the implicit function theorem, and the derivative of r's row `track`
/// (which need not be among `free`) along it: ∂r_track/∂p + ∂r_track/∂w[free] dw/dp.
fn implicit(
    f: &GeneralDesign,
    set: &Kkt,
    w: &DVector<f64>,
    free: &[usize],
    path: DesignPath,
    track: usize,
) -> Option<(DVector<f64>, f64)> {
    let (_, k) = set.evaluate(f, w, true)?;
    let rp = set.residual_partial(f, w, path)?;
    let kk = k.select_rows(free).select_columns(free);
    let rhs = DVector::from_iterator(free.len(), free.iter().map(|&i| -rp[i]));
    let dw = kk.lu().solve(&rhs)?;
    let mut d = rp[track];
    for (c, &i) in free.iter().enumerate() {
        d += k[(track, i)] * dw[c];
    }
    (dw.iter().all(|x| x.is_finite()) && d.is_finite()).then_some((dw, d))
}

/// The grasp's w = (θ, Y, λ, μ) as the equilibrium search found it.
fn grasp_point(f: &GeneralDesign, e: &GeneralEquilibrium) -> DVector<f64> {
    let mut w: Vec<f64> = e.angles.clone();
    w.push(e.y);
    w.extend(e.contacts.iter().map(|c| c.force));
    w.extend(e.limits.iter().map(|l| l.multiplier));
    debug_assert_eq!(e.angles.len(), f.m());
    DVector::from_vec(w)
}

/// dY/dp (mm per unit of p) of an equilibrium for one path by the implicit function theorem on
/// its active set's KKT system; `None` where the path does not apply or the system is singular.
pub fn position_derivative(
    f: &GeneralDesign,
    e: &GeneralEquilibrium,
    path: DesignPath,
) -> Option<f64> {
    path.not_applicable(f).is_none().then_some(())?;
    let set = Kkt::of(e);
    let w0 = grasp_point(f, e);
    let free: Vec<usize> = (0..w0.len()).collect();
    let w = refine(f, &set, &w0, &free)?;
    let m = f.m();
    implicit(f, &set, &w, &free, path, m).map(|(dw, _)| dw[m])
}

// ---- the holding force ------------------------------------------------------------------------

/// The sensitivity of one direction's holding force: d(holding force)/dp per path (N per unit
/// of p), or why the peak is not differentiated.
#[derive(Debug, Clone, PartialEq)]
pub enum PeakSensitivity {
    /// The derivatives, in the order of [`DesignPath::split`].
    Exact(Vec<(String, f64)>),
    /// The peak is not a smooth interior maximum: the reason.
    NotDifferentiable(&'static str),
}

impl PeakSensitivity {
    /// The derivatives by path, `null` when not differentiable.
    pub fn to_json(&self) -> Json {
        match self {
            PeakSensitivity::Exact(v) => by_path(v),
            PeakSensitivity::NotDifferentiable(_) => Json::Null,
        }
    }

    /// Why it is not differentiable, `None` when it is.
    pub fn reason(&self) -> Option<&'static str> {
        match self {
            PeakSensitivity::Exact(_) => None,
            PeakSensitivity::NotDifferentiable(r) => Some(r),
        }
    }

    /// The derivative for one path, if given.
    pub fn get(&self, path: &str) -> Option<f64> {
        match self {
            PeakSensitivity::Exact(v) => v.iter().find(|(p, _)| p == path).map(|(_, d)| *d),
            PeakSensitivity::NotDifferentiable(_) => None,
        }
    }
}

/// Gap (mm) between a peak and the grasp, the end of its branch or a switch of the active set
/// below which the peak counts as lying there (the peak's golden-section search stops at 1e-5
/// mm, the branch's end at 1e-4).
pub const END_GAP: f64 = 1e-3;

/// Iterations of the relaxation at the peak (as the walk's steps).
const RELAX_ITERATIONS: usize = 2_000;

/// The finger relaxed with the object held at `y`, from the walk's last sample before `y`.
fn relaxed_at(
    f: &GeneralDesign,
    w: &GeneralWalk,
    y: f64,
) -> Option<crate::general::pullout::Relaxed> {
    let sign = match w.direction {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    };
    let from = w
        .samples
        .iter()
        .filter(|s| sign * (y - s.y) >= 0.0)
        .max_by(|a, b| (sign * a.y).total_cmp(&(sign * b.y)))
        .or(w.samples.first())?;
    let keys: Vec<Active> = from.relaxed.active.iter().map(|a| a.0).collect();
    let r = relax(f, y, &from.relaxed.angles, &keys, RELAX_ITERATIONS);
    (r.stop == RelaxStop::Converged).then_some(r)
}

/// d(holding force)/dp of one direction's peak for every path of `paths` (see the module's
/// text).
pub fn peak_sensitivity(
    f: &GeneralDesign,
    grasp: &GeneralEquilibrium,
    w: &GeneralWalk,
    peak: &Peak,
    paths: &[DesignPath],
) -> PeakSensitivity {
    use PeakSensitivity::NotDifferentiable as Nd;
    let sign = match w.direction {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    };
    if !(peak.force > 0.0) || (peak.y - grasp.y).abs() < END_GAP {
        return Nd("the grasp resists no force in this direction");
    }
    if (peak.y - peak.end).abs() < END_GAP {
        // The branch ends where a constraint's multiplier vanishes (a bound's reaction, the
        // finger then snapping off it): the peak is that switch point.
        if peak.stop == Stop::Snap
            && let Some(exact) = snap_sensitivity(f, w, peak, sign, paths)
        {
            return exact;
        }
        return Nd(match peak.stop {
            Stop::Snap => "the force peaks where the finger snaps, at the end of its branch",
            Stop::LostContact => {
                "the force peaks where the contact is lost, at the end of its branch"
            }
            Stop::Palm => "the force peaks at the palm",
            Stop::UnstableEquilibrium | Stop::CornerEquilibrium => {
                "the force peaks at the end of its branch"
            }
        });
    }
    let failed = "the energy's derivatives cannot be computed at the peak";
    let Some(r) = relaxed_at(f, w, peak.y) else {
        return Nd(failed);
    };
    let set = Kkt::of_active(&r.active);
    if set.contacts.is_empty() {
        return Nd("no contact at the peak");
    }
    // A switch of the active set at the peak is a kink, not a smooth maximum: differentiated on
    // the switch manifold where it is one the model defines.
    let keys: Vec<Active> = r.active.iter().map(|a| a.0).collect();
    let sides = [-sign * END_GAP, sign * END_GAP]
        .map(|dy| relax(f, peak.y + dy, &r.angles, &keys, RELAX_ITERATIONS));
    if sides
        .iter()
        .any(|side| side.stop != RelaxStop::Converged || !Kkt::of_active(&side.active).same(&set))
    {
        if sides.iter().any(|side| side.stop != RelaxStop::Converged) {
            return Nd("the force peaks where a contact or a bound switches: a kink");
        }
        return kink_sensitivity(f, peak, sign, &sides, paths);
    }
    let m = f.m();
    let mut w0: Vec<f64> = r.angles.clone();
    w0.push(peak.y);
    w0.extend(r.active.iter().map(|a| a.1));
    let w0 = DVector::from_vec(w0);
    let free = without_y(m, w0.len());
    let Some(wp) = refine(f, &set, &w0, &free) else {
        return Nd(failed);
    };
    let mut out = Vec::new();
    for &p in paths {
        match implicit(f, &set, &wp, &free, p, m) {
            Some((_, d)) => out.push((p.to_string(), sign * d)),
            None => return Nd(failed),
        }
    }
    PeakSensitivity::Exact(out)
}

// ---- kinks: the peak where the active set switches ------------------------------------------

/// The condition that, with the KKT rows of the larger active set at the switch (every row but
/// the object's, whose residual is the force), fixes where the active set switches.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SwitchCondition {
    /// A constraint joins or leaves the active set: its multiplier (index in w) is zero there
    /// (a contact whose force vanishes, a bound whose reaction vanishes; where it joins, its gap
    /// is zero with a zero multiplier, the same point).
    Multiplier(usize),
    /// The contact on phalanx i passes from its profile to its end corner: the object lies on
    /// the profile's normal at the corner, (O - K)·τ = 0 with K the corner and τ the profile's
    /// tangent there (Rot(φi)(cos Ψend, -sin Ψend); Ψend = 0 for a straight profile).
    Tip(usize),
}

/// (O - K)·τ (mm) of [`SwitchCondition::Tip`] at (θ, Y), generic for its exact gradient.
fn tip_offset<D: num_dual::DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    i: usize,
    theta: &[D],
    y: &D,
) -> D {
    let (joints, phis) = chain(f, theta);
    let p = &f.phalanges[i];
    let k = corner_point(p, &joints[i], &phis[i]);
    let end = p.end_angle().unwrap_or(0.0);
    let t = rot(&phis[i], [end.cos(), -end.sin()]);
    -k[0].clone() * t[0].clone() + (y.clone() - k[1].clone()) * t[1].clone()
}

/// The switch system R(w) = [r without the object's row m; the switch condition] of the active
/// set `set` (square in w) and, with `jacobian`, ∂R/∂w.
fn switch_residual(
    f: &GeneralDesign,
    set: &Kkt,
    cond: SwitchCondition,
    w: &DVector<f64>,
    jacobian: bool,
) -> Option<(DVector<f64>, DMatrix<f64>)> {
    let m = f.m();
    let (r, k) = set.evaluate(f, w, jacobian)?;
    let size = w.len();
    let rows = without_y(m, size);
    let mut rr = DVector::zeros(size);
    let mut kk = DMatrix::zeros(if jacobian { size } else { 0 }, size);
    for (a, &i) in rows.iter().enumerate() {
        rr[a] = r[i];
        if jacobian {
            kk.set_row(a, &k.row(i));
        }
    }
    let last = size - 1;
    match cond {
        SwitchCondition::Multiplier(idx) => {
            rr[last] = w[idx];
            if jacobian {
                kk[(last, idx)] = 1.0;
            }
        }
        SwitchCondition::Tip(i) => {
            let z = DVector::from_iterator(m + 1, w.iter().take(m + 1).copied());
            let (v, g) = num_dual::gradient(
                |q: DVector<num_dual::DualDVec64>| {
                    let (theta, y) = q.as_slice().split_at(m);
                    tip_offset(f, i, theta, &y[0])
                },
                &z,
            );
            rr[last] = v;
            if jacobian {
                for c in 0..=m {
                    kk[(last, c)] = g[c];
                }
            }
        }
    }
    rr.iter().all(|x| x.is_finite()).then_some((rr, kk))
}

/// The switch point near `w` by Newton steps on R = 0; `None` if they do not converge.
fn switch_point(
    f: &GeneralDesign,
    set: &Kkt,
    cond: SwitchCondition,
    w: &DVector<f64>,
) -> Option<DVector<f64>> {
    let mut w = w.clone();
    for _ in 0..30 {
        let (r, k) = switch_residual(f, set, cond, &w, true)?;
        let step = k.lu().solve(&r)?;
        w -= &step;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        if step
            .iter()
            .zip(w.iter())
            .all(|(s, x)| s.abs() <= 1e-12 * (1.0 + x.abs()))
        {
            let (r, _) = switch_residual(f, set, cond, &w, false)?;
            let worst = r.iter().map(|x| x.abs()).fold(0.0, f64::max);
            return (worst <= 1e-7 * (1.0 + f.robj)).then_some(w);
        }
    }
    None
}

/// dFmax/dp at a switch point w: dw/dp = -(∂R/∂w)⁻¹ ∂R/∂p (∂R/∂p as [`Kkt::residual_partial`]
/// gives ∂r/∂p: the switch condition does not read the design's values but through the chain,
/// and a multiplier's not at all), then dF/dp = ∂r_m/∂p + ∂r_m/∂w dw/dp (F = r_m).
fn switch_derivative(
    f: &GeneralDesign,
    set: &Kkt,
    cond: SwitchCondition,
    w: &DVector<f64>,
    path: DesignPath,
) -> Option<(DVector<f64>, f64)> {
    let m = f.m();
    let (_, kk) = switch_residual(f, set, cond, w, true)?;
    let (_, k) = set.evaluate(f, w, true)?;
    let rp = set.residual_partial(f, w, path)?;
    let size = w.len();
    let mut rhs = DVector::zeros(size);
    for (a, &i) in without_y(m, size).iter().enumerate() {
        rhs[a] = -rp[i];
    }
    if let SwitchCondition::Tip(i) = cond {
        // The corner and the tangent move with the phalanx's length, thickness and radius.
        let p0 = path.value(f)?;
        let h = 1e-3 * p0.abs().max(1.0);
        let z: Vec<f64> = w.iter().take(m + 1).copied().collect();
        let at = |dp: f64| -> Option<f64> {
            let g = path.with(f, p0 + dp)?;
            Some(tip_offset(&g, i, &z[..m], &z[m]))
        };
        let central = |h: f64| -> Option<f64> { Some((at(h)? - at(-h)?) / (2.0 * h)) };
        let (d1, d2) = (central(h)?, central(0.5 * h)?);
        rhs[size - 1] = -(4.0 * d2 - d1) / 3.0;
    }
    let dw = kk.lu().solve(&rhs)?;
    let d = rp[m] + (0..size).map(|c| k[(m, c)] * dw[c]).sum::<f64>();
    d.is_finite().then_some((dw, d))
}

/// The active set of a relaxed finger with w = (θ, Y, multipliers) in [`Kkt::of_active`]'s
/// order.
fn point_of(r: &crate::general::pullout::Relaxed, y: f64) -> (Kkt, DVector<f64>) {
    let set = Kkt::of_active(&r.active);
    let mut w: Vec<f64> = r.angles.clone();
    w.push(y);
    w.extend(
        r.active
            .iter()
            .filter(|a| matches!(a.0, Active::Contact(_)))
            .map(|a| a.1),
    );
    w.extend(
        r.active
            .iter()
            .filter(|a| matches!(a.0, Active::Bound(..)))
            .map(|a| a.1),
    );
    (set, DVector::from_vec(w))
}

/// d(holding force)/dp where the force peaks at a switch of the active set between `sides`
/// (the finger relaxed END_GAP before and after the peak along the walk). The peak is the force
/// at the switch point, one smooth function of p on the switch manifold (the KKT rows of the
/// larger set without the object's row, and the switch condition); the force is continuous
/// there, so each side's one-sided form F_p + F_Y dY*/dp gives the same number (a unit test
/// checks it). Kinks of other kinds (two constraints switching at once) keep their reason.
fn kink_sensitivity(
    f: &GeneralDesign,
    peak: &Peak,
    sign: f64,
    sides: &[crate::general::pullout::Relaxed; 2],
    paths: &[DesignPath],
) -> PeakSensitivity {
    use PeakSensitivity::NotDifferentiable as Nd;
    let kink = "the force peaks where a contact or a bound switches: a kink";
    let ys = [peak.y - sign * END_GAP, peak.y + sign * END_GAP];
    let (a, wa) = point_of(&sides[0], ys[0]);
    let (b, wb) = point_of(&sides[1], ys[1]);
    let keys = |k: &Kkt| -> Vec<Active> {
        let mut v: Vec<Active> = k.contacts.iter().map(|&c| Active::Contact(c)).collect();
        v.extend(k.limits.iter().map(|&(j, b)| Active::Bound(j, b)));
        v
    };
    let (ka, kb) = (keys(&a), keys(&b));
    let only = |x: &[Active], y: &[Active]| -> Vec<Active> {
        x.iter().copied().filter(|k| !y.contains(k)).collect()
    };
    let (extra_a, extra_b) = (only(&ka, &kb), only(&kb, &ka));
    // The larger set, its point and the switch condition.
    let m = f.m();
    let index = |set: &Kkt, key: Active| -> Option<usize> {
        match key {
            Active::Contact(c) => set.contacts.iter().position(|&x| x == c).map(|i| m + 1 + i),
            Active::Bound(j, bk) => set
                .limits
                .iter()
                .position(|&x| x == (j, bk))
                .map(|l| m + 1 + set.contacts.len() + l),
        }
    };
    let (set, w0, cond) = match (extra_a.as_slice(), extra_b.as_slice()) {
        ([k], []) => match index(&a, *k) {
            Some(i) => (a, wa, SwitchCondition::Multiplier(i)),
            None => return Nd(kink),
        },
        ([], [k]) => match index(&b, *k) {
            Some(i) => (b, wb, SwitchCondition::Multiplier(i)),
            None => return Nd(kink),
        },
        // The contact passes from a profile to its end corner (or back): the profile's side.
        ([Active::Contact(Candidate::Profile(i))], [Active::Contact(Candidate::Corner(j))])
            if i == j =>
        {
            (a, wa, SwitchCondition::Tip(*i))
        }
        ([Active::Contact(Candidate::Corner(j))], [Active::Contact(Candidate::Profile(i))])
            if i == j =>
        {
            (b, wb, SwitchCondition::Tip(*i))
        }
        _ => {
            return Nd(
                "the force peaks where two contacts or bounds switch at once: a kink, not differentiated",
            );
        }
    };
    let failed = "the energy's derivatives cannot be computed at the peak";
    let Some(w) = switch_point(f, &set, cond, &w0) else {
        return Nd(failed);
    };
    // The switch is the peak: within the golden-section search's resolution of it, with the
    // force the walk found there, and the force falls on both sides of it.
    let Some((r, _)) = set.evaluate(f, &w, false) else {
        return Nd(failed);
    };
    let fmax = sign * r[m];
    let below = sides.iter().all(|s| sign * s.force < fmax);
    if !((w[m] - peak.y).abs() < KINK_GAP
        && (fmax - peak.force).abs() < 1e-4 * (1.0 + fmax)
        && below)
    {
        return Nd(
            "the force peaks next to a switch of a contact or a bound: neither the kink nor a resolved smooth maximum",
        );
    }
    let mut out = Vec::new();
    for &p in paths {
        match switch_derivative(f, &set, cond, &w, p) {
            Some((_, d)) => out.push((p.to_string(), sign * d)),
            None => return Nd(failed),
        }
    }
    PeakSensitivity::Exact(out)
}

/// d(holding force)/dp where the force peaks at the end of its branch, the finger snapping, if
/// the branch ends where one active constraint's multiplier vanishes (a bound's reaction: the
/// finger leaves the bound and finds no minimum near; Fig. 5's finger pushed in): the switch
/// point of [`SwitchCondition::Multiplier`], as at a kink. `None` where no such switch lies at
/// the end (the caller gives its reason).
fn snap_sensitivity(
    f: &GeneralDesign,
    w: &GeneralWalk,
    peak: &Peak,
    sign: f64,
    paths: &[DesignPath],
) -> Option<PeakSensitivity> {
    let r = relaxed_at(f, w, peak.y)?;
    let (set, w0) = point_of(&r, peak.y);
    let m = f.m();
    let before = relaxed_at(f, w, peak.y - sign * END_GAP)?;
    for idx in m + 1..w0.len() {
        let cond = SwitchCondition::Multiplier(idx);
        let Some(ws) = switch_point(f, &set, cond, &w0) else {
            continue;
        };
        let (res, _) = set.evaluate(f, &ws, false)?;
        let fmax = sign * res[m];
        // The switch is the branch's end (found to 1e-4 mm) and the force rises into it.
        if (ws[m] - peak.end).abs() < 2e-4
            && (fmax - peak.force).abs() < 1e-4 * (1.0 + fmax)
            && sign * before.force < fmax
        {
            let mut out = Vec::new();
            for &p in paths {
                out.push((
                    p.to_string(),
                    sign * switch_derivative(f, &set, cond, &ws, p)?.1,
                ));
            }
            return Some(PeakSensitivity::Exact(out));
        }
    }
    None
}

/// Gap (mm) between a peak and a switch of the active set below which the peak is the switch:
/// ten times the golden-section search's resolution (1e-5 mm).
const KINK_GAP: f64 = 1e-4;

/// The holding force's sensitivities out and in.
#[derive(Debug, Clone, PartialEq)]
pub struct HoldingSensitivity {
    /// Pulled out.
    pub out: PeakSensitivity,
    /// Pushed in.
    pub inward: PeakSensitivity,
}

/// Every sensitivity of one stable grasp of a general design.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralSensitivity {
    /// dY/dp (mm per unit of p) for each path with a derivative, in [`DesignPath::split`]'s
    /// order; NaN where the KKT system is singular.
    pub y: Vec<(String, f64)>,
    /// The paths left out, and why.
    pub skipped: Vec<(String, &'static str)>,
    /// The holding force's sensitivities (`None` when not asked for: they walk the branch each
    /// way).
    pub holding_force: Option<HoldingSensitivity>,
}

/// The holding force's sensitivities from the walks out and in and their peaks.
pub fn holding_sensitivity_of(
    f: &GeneralDesign,
    grasp: &GeneralEquilibrium,
    holding: &Holding,
    out: &GeneralWalk,
    inward: &GeneralWalk,
) -> HoldingSensitivity {
    let (paths, _) = DesignPath::split(f);
    HoldingSensitivity {
        out: peak_sensitivity(f, grasp, out, &holding.out, &paths),
        inward: peak_sensitivity(f, grasp, inward, &holding.inward, &paths),
    }
}

/// The sensitivities of a stable grasp: dY/dp always, the holding force's when `holding` is set.
pub fn sensitivity(
    f: &GeneralDesign,
    grasp: &GeneralEquilibrium,
    holding: bool,
) -> GeneralSensitivity {
    let (paths, skipped) = DesignPath::split(f);
    let y = paths
        .iter()
        .map(|&p| {
            (
                p.to_string(),
                position_derivative(f, grasp, p).unwrap_or(f64::NAN),
            )
        })
        .collect();
    let holding_force = holding.then(|| {
        let out = walk(f, grasp, Direction::Out);
        let inward = walk(f, grasp, Direction::In);
        let h = holding_of(f, &out, &inward);
        holding_sensitivity_of(f, grasp, &h, &out, &inward)
    });
    GeneralSensitivity {
        y,
        skipped,
        holding_force,
    }
}

/// The sensitivities of every stable valid grasp of a design's equilibria `eqs`, by index.
pub fn grasp_sensitivities(
    f: &GeneralDesign,
    eqs: &[GeneralEquilibrium],
    holding: bool,
) -> Vec<Option<GeneralSensitivity>> {
    eqs.iter()
        .map(|e| is_stable_grasp(e).then(|| sensitivity(f, e, holding)))
        .collect()
}

fn by_path(values: &[(String, f64)]) -> Json {
    Json::Object(
        values
            .iter()
            .map(|(p, v)| (p.clone(), Json::from(*v)))
            .collect::<Map<_, _>>(),
    )
}

impl GeneralSensitivity {
    /// dY/dp for one path, if it applies.
    pub fn dy(&self, path: &str) -> Option<f64> {
        self.y.iter().find(|(p, _)| p == path).map(|(_, d)| *d)
    }

    /// The JSON object of the paper form's `sensitivity` field, keyed by path:
    /// `{"Y": {path: dY/dp}, "holding_force": {"out": {...} | null, "in": {...} | null,
    /// "not_differentiable": {direction: reason}}, "skipped": {path: reason}}`; `holding_force`
    /// is `null` when not computed.
    pub fn to_json(&self) -> Json {
        sensitivity_json(
            by_path(&self.y),
            self.holding_force.as_ref().map(|h| {
                [
                    (h.out.to_json(), h.out.reason()),
                    (h.inward.to_json(), h.inward.reason()),
                ]
            }),
            self.skipped.iter().map(|(p, r)| (p.clone(), *r)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::finger::design::Design;
    use crate::general::equilibria::find_general_equilibria;

    /// The one-sided form F_p + F_Y dY*/dp of the force on one side's active set at the switch
    /// point w (F_p, F_Y from that set's KKT system with the object held: the smooth peak's
    /// formula, and its Y-derivative), with dY*/dp from the switch system.
    fn one_sided(f: &GeneralDesign, set: &Kkt, w: &DVector<f64>, p: DesignPath, dys: f64) -> f64 {
        let m = f.m();
        let free = without_y(m, w.len());
        let (_, fp) = implicit(f, set, w, &free, p, m).unwrap();
        let (_, k) = set.evaluate(f, w, true).unwrap();
        let kk = k.select_rows(&free).select_columns(&free);
        let ky = DVector::from_iterator(free.len(), free.iter().map(|&i| -k[(i, m)]));
        let dwdy = kk.lu().solve(&ky).unwrap();
        let fy = k[(m, m)]
            + free
                .iter()
                .enumerate()
                .map(|(c, &i)| k[(m, i)] * dwdy[c])
                .sum::<f64>();
        fp + fy * dys
    }

    #[test]
    fn both_sides_of_the_profile_to_corner_kink_give_the_same_total_derivative() {
        // Fig. 5's finger pulled out: against the limit, the contact passes from the distal
        // profile (rising force) to its end corner (falling).
        let d = Design::from_sources(None, &["theta2_ml=0.7853981633974483"]).unwrap();
        let f = GeneralDesign::from_paper(&d);
        let e = find_general_equilibria(&f)
            .into_iter()
            .find(is_stable_grasp)
            .unwrap();
        let out = walk(&f, &e, Direction::Out);
        let inward = walk(&f, &e, Direction::In);
        let peak = holding_of(&f, &out, &inward).out;
        let (paths, _) = DesignPath::split(&f);
        let exact = peak_sensitivity(&f, &e, &out, &peak, &paths);
        assert!(exact.reason().is_none(), "{:?}", exact.reason());
        let r = relaxed_at(&f, &out, peak.y - END_GAP).unwrap();
        let (profile, w0) = point_of(&r, peak.y - END_GAP);
        let cond = SwitchCondition::Tip(1);
        let ws = switch_point(&f, &profile, cond, &w0).unwrap();
        let mut corner = profile.clone();
        for c in &mut corner.contacts {
            if *c == Candidate::Profile(1) {
                *c = Candidate::Corner(1);
            }
        }
        assert_ne!(corner, profile);
        // The same KKT point on both sides: the corner's gap vanishes there too, and both
        // stationarity residuals are zero (the gaps are tangent at the tip).
        let (rp, kp) = profile.evaluate(&f, &ws, true).unwrap();
        let (rc, kc) = corner.evaluate(&f, &ws, true).unwrap();
        let m = f.m();
        for i in 0..rp.len() {
            if i != m {
                assert!(
                    rp[i].abs() < 1e-7 && rc[i].abs() < 1e-7,
                    "[{i}] {} {}",
                    rp[i],
                    rc[i]
                );
            }
        }
        assert!((rp[m] - rc[m]).abs() < 1e-9, "{} vs {}", rp[m], rc[m]);
        // A kink: the two sides' Hessians differ.
        assert!((kp[(m, m)] - kc[(m, m)]).abs() + (kp[(0, 0)] - kc[(0, 0)]).abs() > 1e-6);
        for p in paths {
            let (dw, d) = switch_derivative(&f, &profile, cond, &ws, p).unwrap();
            let want = exact.get(&p.to_string()).unwrap();
            assert!((d - want).abs() < 1e-12 * (1.0 + want.abs()));
            let a = one_sided(&f, &profile, &ws, p, dw[m]);
            let b = one_sided(&f, &corner, &ws, p, dw[m]);
            let tol = 1e-6 * (1.0 + d.abs());
            assert!((a - d).abs() < tol, "{p}: profile side {a} vs {d}");
            assert!((b - d).abs() < tol, "{p}: corner side {b} vs {d}");
        }
    }
}

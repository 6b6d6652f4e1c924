//! The paper's published numbers in one place, each with the table, figure or section it is
//! printed in (Kragten, Baril, Gosselin, Herder, *Stable Precision Grasps by Underactuated
//! Fingers*). Nothing here is computed: these are the values the model is checked against
//! (`reproduce`, `tests/paper.rs`). Where the paper leaves a value implicit, the value MODEL.md
//! infers is marked as such.
//!
//! Units: mm, N, rad; stiffness K in N·mm/rad.

/// Table I, constant parameters: half of the palm width L0 (mm).
pub const L0: f64 = 40.0;
/// Table I, constant parameters: length of the proximal phalanx L1 (mm).
pub const L1: f64 = 80.0;
/// Table I, constant parameters: length of the distal phalanx L2 (mm).
pub const L2: f64 = 85.0;
/// Table I, constant parameters: tension in the cable Fa (N).
pub const FA: f64 = 12.8;
/// Table I, constant parameters: radius of the distal pulley r2 (mm).
pub const R2: f64 = 4.7;

/// Table I, variable parameters: the interval of the proximal pulley radius r1 (mm).
pub const R1_INTERVAL: (f64, f64) = (6.0, 20.0);
/// Table I, variable parameters: the interval of the distal phalanx's radius Rph (mm); also the
/// abscissa of Figs. 10 and 11.
pub const RPH_INTERVAL: (f64, f64) = (80.0, 250.0);
/// Table I, variable parameters: the interval of the mechanical limit θ2ML (rad).
pub const THETA2_ML_INTERVAL: (f64, f64) = (-1.0, 1.5);
/// Table I, variable parameters: the interval of the spring's stiffness K (N·mm/rad).
pub const K_INTERVAL: (f64, f64) = (0.0, 200.0);
/// Table I, variable parameters: the interval of the spring's initial angle θ20 (rad).
pub const THETA20_INTERVAL: (f64, f64) = (-1.0, 1.5);
/// Table I (title) and Section II.C: the reference objects' radii Robj (mm).
pub const OBJECTS: [f64; 3] = [20.0, 40.0, 55.0];

/// Table II and the caption of Table III: the mechanical limit of the experiments θ2ML (rad).
pub const THETA2_ML_EXPERIMENTS: f64 = 0.78;
/// Section II.D and the caption of Fig. 8: the mechanical limit of the straight phalanx in the
/// experiments θ2ML (rad).
pub const THETA2_ML_STRAIGHT: f64 = 1.22;
/// The caption of Fig. 5 and Section IV.B: the mechanical limit of the calculations θ2ML = π/4 rad.
pub const THETA2_ML_FIGURES: f64 = std::f64::consts::FRAC_PI_4;
/// Table II: the curvatures of the distal phalanx in the experiments Rph (mm), ∞ = straight.
pub const RPH_EXPERIMENTS: [f64; 5] = [80.0, 90.0, 140.0, 200.0, f64::INFINITY];
/// Table II: the proximal pulley radii of the experiments r1 (mm), 10.0 for r2/r1 = 0.47 and
/// 15.5 for r2/r1 = 0.30.
pub const R1_EXPERIMENTS: [f64; 2] = [15.5, 10.0];
/// Table II and the caption of Fig. 9: the spring's stiffness in the experiments K
/// (N·mm/rad).
pub const K_EXPERIMENTS: f64 = 55.0;
/// Table II prints θ20 = 0.52 rad; the caption of Fig. 9 says "approximately θ20 = −0.52 rad",
/// the value that reproduces its finding (MODEL.md). This is the caption's value (rad).
pub const THETA20_EXPERIMENTS: f64 = -0.52;

/// One cell of Table III: the stable equilibrium position Yobj (mm) for one object, `None`
/// where the table prints "-".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableIIICell {
    /// Object radius Robj (mm).
    pub robj: f64,
    /// The mean of the measured positions (mm), the number outside the brackets.
    pub measured: Option<f64>,
    /// The calculated position (mm), the number between brackets.
    pub calculated: Option<f64>,
}

/// One row of Table III: one finger, three objects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableIIIRow {
    /// Curvature of the distal phalanx Rph (mm); infinite for the straight phalanx.
    pub rph: f64,
    /// The pulley ratio r2/r1 as printed (0.30 or 0.47).
    pub ratio: f64,
    /// The proximal pulley radius r1 (mm) the ratio stands for (Table II; MODEL.md).
    pub r1: f64,
    /// The cells for Robj = 20, 40 and 55 mm.
    pub cells: [TableIIICell; 3],
}

const fn cell(robj: f64, measured: Option<f64>, calculated: Option<f64>) -> TableIIICell {
    TableIIICell {
        robj,
        measured,
        calculated,
    }
}

const fn row(rph: f64, ratio: f64, r1: f64, cells: [(Option<f64>, Option<f64>); 3]) -> TableIIIRow {
    TableIIIRow {
        rph,
        ratio,
        r1,
        cells: [
            cell(20.0, cells[0].0, cells[0].1),
            cell(40.0, cells[1].0, cells[1].1),
            cell(55.0, cells[2].0, cells[2].1),
        ],
    }
}

const DASH: (Option<f64>, Option<f64>) = (None, None);

/// Table III: the mean of the measured stable equilibrium positions, with the calculated ones
/// between brackets, all against the mechanical limit at θ2ML = 0.78 rad. Rows in the printed
/// order: r2/r1 = 0.30 (Rph 80, 90, 140, 200, ∞), then r2/r1 = 0.47.
pub const TABLE_III: [TableIIIRow; 10] = [
    row(
        80.0,
        0.30,
        15.5,
        [
            (Some(119.0), Some(119.4)),
            (Some(133.0), Some(133.6)),
            (Some(140.0), Some(141.5)),
        ],
    ),
    row(
        90.0,
        0.30,
        15.5,
        [
            (Some(124.0), Some(123.1)),
            (Some(137.0), Some(138.4)),
            (Some(146.0), Some(147.0)),
        ],
    ),
    row(
        140.0,
        0.30,
        15.5,
        [(Some(141.0), Some(140.2)), (Some(159.0), Some(160.2)), DASH],
    ),
    row(200.0, 0.30, 15.5, [(Some(161.0), Some(158.3)), DASH, DASH]),
    row(f64::INFINITY, 0.30, 15.5, [DASH, DASH, DASH]),
    row(80.0, 0.47, 10.0, [DASH, DASH, DASH]),
    row(90.0, 0.47, 10.0, [DASH, DASH, DASH]),
    row(140.0, 0.47, 10.0, [DASH, (None, Some(160.2)), DASH]),
    row(200.0, 0.47, 10.0, [(Some(166.0), Some(158.3)), DASH, DASH]),
    row(f64::INFINITY, 0.47, 10.0, [DASH, DASH, DASH]),
];

/// The equilibria an energy figure (Figs. 4-6) prints in its caption, for Rph = 140 mm,
/// Robj = 20 mm, r2/r1 = 0.30.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandscapeFigure {
    /// The unstable equilibrium's position Yobj (mm).
    pub unstable_y: f64,
    /// The stable equilibrium's position Yobj (mm), `None` where the caption shows none.
    pub stable_y: Option<f64>,
}

/// Fig. 4 (curved phalanx, no limit, no spring): one equilibrium, a saddle.
pub const FIG4: LandscapeFigure = LandscapeFigure {
    unstable_y: 112.6,
    stable_y: None,
};
/// Fig. 4's caption: where θ1 rapidly decreases as the object is pulled out, Yobj (mm).
pub const FIG4_SNAP_Y: f64 = 113.0;
/// Fig. 5 (curved phalanx and the limit θ2ML = π/4): unstable free-state equilibrium and the
/// stable one against the limit.
pub const FIG5: LandscapeFigure = LandscapeFigure {
    unstable_y: 112.6,
    stable_y: Some(140.2),
};
/// Fig. 6 (curved phalanx and a spring, no limit): unstable and stable equilibria.
pub const FIG6: LandscapeFigure = LandscapeFigure {
    unstable_y: 116.2,
    stable_y: Some(153.6),
};
/// Fig. 6's caption: the spring's stiffness K (N·mm/rad).
pub const FIG6_K: f64 = 70.0;
/// Fig. 6's caption: the spring's initial angle θ20 (rad).
pub const FIG6_THETA20: f64 = 0.40;

/// Fig. 7: the objects pulled out of the finger with Rph = 140 mm against θ2ML = 0.78 rad
/// (mm); their stable crossings are Table III's row Rph 140, r2/r1 0.30 (none for 55 mm).
pub const FIG7_OBJECTS: [f64; 3] = OBJECTS;
/// Fig. 8: the fingers holding Robj = 20 mm against θ2ML = 0.78 rad (1.22 rad when straight),
/// Rph (mm); their stable crossings are Table III's column Robj 20, r2/r1 0.30 (none when
/// straight).
pub const FIG8_RPH: [f64; 5] = RPH_EXPERIMENTS;
/// Fig. 9: the fingers with a spring (K = 55 N·mm/rad, θ20 = −0.52 rad, no limit), Rph (mm);
/// the caption: "No stable precision grasps were observed".
pub const FIG9_RPH: [f64; 5] = RPH_EXPERIMENTS;

/// Section II.A: the reference gripper's grid, L0 from 10 to 80 mm.
pub const SECTION_II_A_L0: (f64, f64) = (10.0, 80.0);
/// Section II.A: the reference gripper's grid, L1 from 40 to 120 mm (L2 = 160 − L1).
pub const SECTION_II_A_L1: (f64, f64) = (40.0, 120.0);
/// Section II.A: the reference gripper's grid, r2/r1 from 0.2 to 0.8.
pub const SECTION_II_A_RATIO: (f64, f64) = (0.2, 0.8);
/// Section II.A: the constant finger length L1 + L2 (mm).
pub const SECTION_II_A_FINGER_LENGTH: f64 = 160.0;
/// Section II.A: the object's radius Robj (mm).
pub const SECTION_II_A_ROBJ: f64 = 20.0;
/// Section II.A: the actuation torque Fa r1 (N·mm).
pub const SECTION_II_A_FA_R1: f64 = 1000.0;
/// Section II.A's finding: "For all combinations of these values, one or even two eigenvalues
/// of the Hessian matrix were negative" (the fewest and most negative eigenvalues).
pub const SECTION_II_A_NEGATIVE_EIGENVALUES: (usize, usize) = (1, 2);

/// Section IV.B: the curvatures of the two-finger study Rph (mm), with θ2ML = π/4 and
/// r2/r1 = 0.3; finding: every grasp against the limit is also stable in x.
pub const SECTION_IV_B_RPH: [f64; 4] = [80.0, 90.0, 140.0, 200.0];

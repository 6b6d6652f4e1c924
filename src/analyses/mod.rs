//! What a designer asks of a finger, each answered from the equilibria of the finger model:
//! the pull-out curve ([`pullout`], Section II.D), the energy landscape ([`landscape`]), the
//! feasible interval of one parameter ([`limits`], Figs. 11-12), a two-parameter design map
//! ([`map`]), equilibria along one parameter ([`sweep`], Fig. 10), design synthesis
//! ([`synthesis`], Section IV.A), how good a grasp is ([`quality`]: basin, holding force,
//! barrier, stiffness) and several designs side by side ([`compare`]).

pub mod compare;
pub mod landscape;
pub mod limits;
pub mod map;
pub mod pullout;
pub mod quality;
pub mod sensitivity;
pub mod sweep;
pub mod synthesis;
pub mod tolerance;

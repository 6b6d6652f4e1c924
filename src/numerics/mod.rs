//! Numerical building blocks that know nothing of fingers: a complete 1-D root search with
//! exact derivatives ([`roots`]) and checked parameter ranges ([`range`]).

pub mod range;
pub mod roots;

//! Statistical test harnesses shared by every sampler's tests.

pub mod chi2;

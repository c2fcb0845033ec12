//! Plots of time-domain result files (to be written).

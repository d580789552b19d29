//! hexapod

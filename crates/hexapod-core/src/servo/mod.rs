//! Servo definitions shared by the simulator's servo model, the Dynamixel emulator and the
//! driver: one place for each control-table register, unit conversion and motor constant.

pub mod ax12;

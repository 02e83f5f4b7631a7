//! Models in Cartesian variables: TN D-5117 launch phases, TM X-67886 space
//! tug (3D), the low-thrust Cartesian system with mass (pykep's), and a planar
//! low-thrust model for minimum-time transfers.

pub mod cartesian_mass;
pub mod launch_regular_free;
pub mod launch_regular_planar;
pub mod launch_singular_free;
pub mod launch_singular_planar;
pub mod planar_thrust;
pub mod space_tug;

//! Models in Cartesian 3D variables: TN D-5117 launch phases, TM X-67886 space
//! tug, and the low-thrust Cartesian system with mass (pykep's).

pub mod cartesian_mass;
pub mod launch_regular_free;
pub mod launch_regular_planar;
pub mod launch_singular_free;
pub mod launch_singular_planar;
pub mod space_tug;

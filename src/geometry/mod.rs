//! Rays and shapes: z-aligned convex bodies (box, cylinder, infinite slab), the faces two of
//! them share, planar opaque surfaces, direction frames, the sine and cosine of a uniform
//! azimuth and direction samplers.

pub mod azimuth;
pub mod contact;
pub mod frame;
pub mod planar;
pub mod sampling;
pub mod shape;

pub use planar::Planar;
pub use shape::{Face, FaceHit, Shape};

//! Shewchuk's adaptive exact predicates (the `robust` crate, spade's own) for the interaction
//! mesh's Delaunay triangulation (wasm/src/mesh/robust_predicates.h): exact signs without
//! interval arithmetic, so without rounding modes (WebAssembly has none) or C++ exceptions.
//!
//! ```c
//! double duet_orient3d(const double* a, const double* b, const double* c, const double* d);
//! double duet_insphere(const double* a, const double* b, const double* c, const double* d, const double* e);
//! double duet_orient2d(const double* a, const double* b, const double* c);
//! double duet_incircle(const double* a, const double* b, const double* c, const double* d);
//! ```
//! Each point is three doubles (x, y, z), two (x, y) for the 2D ones. The sign is exact (the
//! value is not): `duet_orient3d` is positive when d lies below the plane through a, b, c (a, b, c
//! counter-clockwise seen from above), `duet_insphere` positive when e lies inside the sphere
//! through a, b, c, d if `duet_orient3d(a, b, c, d)` is positive (the sign flips otherwise), zero
//! on it; the 2D ones below.

use robust::Coord3D;

/// # Safety
/// `p` must point to three readable doubles.
unsafe fn coord(p: *const f64) -> Coord3D<f64> {
    let s = core::slice::from_raw_parts(p, 3);
    Coord3D {
        x: s[0],
        y: s[1],
        z: s[2],
    }
}

/// # Safety
/// `p` must point to two readable doubles.
unsafe fn coord2(p: *const f64) -> robust::Coord<f64> {
    let s = core::slice::from_raw_parts(p, 2);
    robust::Coord { x: s[0], y: s[1] }
}

/// C ABI: see the module documentation.
///
/// # Safety
/// Each pointer must point to three readable doubles.
#[no_mangle]
pub unsafe extern "C" fn duet_orient3d(
    a: *const f64,
    b: *const f64,
    c: *const f64,
    d: *const f64,
) -> f64 {
    robust::orient3d(coord(a), coord(b), coord(c), coord(d))
}

/// C ABI: see the module documentation.
///
/// # Safety
/// Each pointer must point to three readable doubles.
#[no_mangle]
pub unsafe extern "C" fn duet_insphere(
    a: *const f64,
    b: *const f64,
    c: *const f64,
    d: *const f64,
    e: *const f64,
) -> f64 {
    robust::insphere(coord(a), coord(b), coord(c), coord(d), coord(e))
}

/// C ABI: the sign of `robust::orient2d` of three points of two doubles (x, y) each: positive
/// when a, b, c are counter-clockwise, zero when collinear.
///
/// # Safety
/// Each pointer must point to two readable doubles.
#[no_mangle]
pub unsafe extern "C" fn duet_orient2d(a: *const f64, b: *const f64, c: *const f64) -> f64 {
    robust::orient2d(coord2(a), coord2(b), coord2(c))
}

/// C ABI: the sign of `robust::incircle` of four points of two doubles (x, y) each: positive
/// when d lies inside the circle through a, b, c if these are counter-clockwise (the sign flips
/// otherwise), zero on it.
///
/// # Safety
/// Each pointer must point to two readable doubles.
#[no_mangle]
pub unsafe extern "C" fn duet_incircle(
    a: *const f64,
    b: *const f64,
    c: *const f64,
    d: *const f64,
) -> f64 {
    robust::incircle(coord2(a), coord2(b), coord2(c), coord2(d))
}

//! duet-spade: Duet's planar (ground-plane) geometry, built on spade's 2D Delaunay
//! triangulation, and the interaction mesh's exact 3D predicates (`predicates`, the robust
//! crate), exposed through a plain C ABI so the C++ engine can link it both natively and
//! inside the Emscripten (pthreads) WebAssembly module.
//!
//! C ABI (see wasm/src/geometry/support_polygon.h for the C++ wrapper):
//!
//! ```c
//! size_t duet_convex_hull_2d(const double* xy, size_t n, uint32_t* out_idx, size_t cap);
//! ```
//! `xy` holds `n` points as x0,y0,x1,y1,...  The function returns the number `h` of convex
//! hull vertices and writes their input indices, counter-clockwise, starting at the
//! lexicographically smallest point (min x, then min y), into `out_idx[0..min(h, cap)]`.
//! If `h > cap` only `cap` indices are written; call again with a larger buffer (`h` never
//! exceeds `n`). Conventions, chosen for foot-contact points:
//! - duplicates: exact duplicates collapse to one hull vertex, reported with the index of
//!   its first occurrence in the input;
//! - collinear points on a hull edge are not hull vertices (only strict corners are kept);
//! - all points on one line: the hull is the segment between the two extreme points (h = 2);
//!   a single distinct point: h = 1; no valid point: h = 0;
//! - points with a non-finite coordinate (or beyond spade's allowed range) are ignored;
//!   tiny coordinates are flushed with `spade::mitigate_underflow`.
//! The function never panics on any input (a null pointer with n > 0 returns 0).

pub mod predicates;

use spade::{DelaunayTriangulation, Point2, Triangulation};

// Inside an Emscripten module Rust must allocate through the C allocator: with Rust's own
// wasm32 allocator (dlmalloc over memory.grow) the linked module hangs.
#[cfg(target_arch = "wasm32")]
mod c_alloc {
    use core::alloc::{GlobalAlloc, Layout};

    extern "C" {
        fn malloc(size: usize) -> *mut u8;
        fn free(p: *mut u8);
        fn realloc(p: *mut u8, size: usize) -> *mut u8;
        fn posix_memalign(out: *mut *mut u8, align: usize, size: usize) -> i32;
    }

    // Emscripten's malloc returns 8-byte aligned blocks at least on wasm32.
    const MALLOC_ALIGN: usize = 8;

    pub struct CAllocator;

    unsafe impl GlobalAlloc for CAllocator {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            if layout.align() <= MALLOC_ALIGN {
                malloc(layout.size())
            } else {
                let mut p: *mut u8 = core::ptr::null_mut();
                let align = layout.align().max(core::mem::size_of::<usize>());
                if posix_memalign(&mut p, align, layout.size()) == 0 {
                    p
                } else {
                    core::ptr::null_mut()
                }
            }
        }
        unsafe fn dealloc(&self, p: *mut u8, _layout: Layout) {
            free(p)
        }
        unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            if layout.align() <= MALLOC_ALIGN {
                realloc(p, new_size)
            } else {
                let new_layout = Layout::from_size_align_unchecked(new_size, layout.align());
                let q = self.alloc(new_layout);
                if !q.is_null() {
                    core::ptr::copy_nonoverlapping(p, q, layout.size().min(new_size));
                    free(p);
                }
                q
            }
        }
    }

    #[global_allocator]
    static GLOBAL: CAllocator = CAllocator;
}

fn lex_less(a: Point2<f64>, b: Point2<f64>) -> bool {
    a.x < b.x || (a.x == b.x && a.y < b.y)
}

fn orient(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

/// Convex hull of `pts` as input indices, counter-clockwise, starting at the
/// lexicographically smallest point. See the crate documentation for the conventions.
pub fn convex_hull_indices(pts: &[[f64; 2]]) -> Vec<u32> {
    let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    // first_index[vertex handle index] = index of the first input point at that position
    let mut first_index: Vec<u32> = Vec::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        let q = spade::mitigate_underflow(Point2::new(p[0], p[1]));
        if spade::validate_vertex(&q).is_err() {
            continue;
        }
        match dt.insert(q) {
            Ok(h) => {
                if h.index() == first_index.len() {
                    first_index.push(i as u32);
                }
                // else: an exact duplicate of an existing vertex; keep the first index
            }
            Err(_) => continue,
        }
    }
    let nv = dt.num_vertices();
    if nv == 0 {
        return Vec::new();
    }
    let positions: Vec<Point2<f64>> = dt.vertices().map(|v| v.position()).collect();
    if nv == 1 {
        return vec![first_index[0]];
    }
    if dt.all_vertices_on_line() {
        // The lexicographic extremes of collinear points are the segment's end points.
        let (mut lo, mut hi) = (0usize, 0usize);
        for (vi, &p) in positions.iter().enumerate() {
            if lex_less(p, positions[lo]) {
                lo = vi;
            }
            if lex_less(positions[hi], p) {
                hi = vi;
            }
        }
        return vec![first_index[lo], first_index[hi]];
    }
    // spade walks the hull clockwise; collect the edge origins and reverse to CCW.
    let mut ring: Vec<(usize, Point2<f64>)> = dt
        .convex_hull()
        .map(|e| (e.from().fix().index(), e.from().position()))
        .collect();
    ring.reverse();
    // Rotate so that the lexicographically smallest vertex (always a strict corner) is first.
    let start = (0..ring.len())
        .min_by(|&a, &b| {
            let (pa, pb) = (ring[a].1, ring[b].1);
            pa.x.partial_cmp(&pb.x)
                .unwrap()
                .then(pa.y.partial_cmp(&pb.y).unwrap())
        })
        .unwrap();
    ring.rotate_left(start);
    // Drop hull vertices that lie on the segment between their neighbours.
    let mut kept: Vec<(usize, Point2<f64>)> = Vec::with_capacity(ring.len());
    for &v in ring.iter() {
        while kept.len() >= 2 && orient(kept[kept.len() - 2].1, kept[kept.len() - 1].1, v.1) <= 0.0 {
            kept.pop();
        }
        kept.push(v);
    }
    while kept.len() >= 3 && orient(kept[kept.len() - 2].1, kept[kept.len() - 1].1, kept[0].1) <= 0.0 {
        kept.pop();
    }
    kept.into_iter().map(|(vi, _)| first_index[vi]).collect()
}

/// C ABI: see the crate documentation.
///
/// # Safety
/// `xy` must point to `2 * n` readable doubles and `out_idx` to `cap` writable `u32`s
/// (either may be null when the corresponding length is 0).
#[no_mangle]
pub unsafe extern "C" fn duet_convex_hull_2d(
    xy: *const f64,
    n: usize,
    out_idx: *mut u32,
    cap: usize,
) -> usize {
    if n == 0 || xy.is_null() {
        return 0;
    }
    let flat = core::slice::from_raw_parts(xy, 2 * n);
    let pts: Vec<[f64; 2]> = flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let hull = convex_hull_indices(&pts);
    if !out_idx.is_null() {
        let m = hull.len().min(cap);
        core::ptr::copy_nonoverlapping(hull.as_ptr(), out_idx, m);
    }
    hull.len()
}

/// C ABI: version string of this crate (static, NUL-terminated).
#[no_mangle]
pub extern "C" fn duet_spade_version() -> *const core::ffi::c_char {
    concat!("duet-spade ", env!("CARGO_PKG_VERSION"), " (spade 2)\0").as_ptr() as *const core::ffi::c_char
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_with_duplicates_and_collinear() {
        let pts = [
            [0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0],
            [0.5, 0.0], [1.0, 0.5], [0.0, 0.0], [0.5, 0.5], [1.0, 1.0],
        ];
        assert_eq!(convex_hull_indices(&pts), vec![0, 1, 2, 3]);
    }

    #[test]
    fn degenerate() {
        assert_eq!(convex_hull_indices(&[]), Vec::<u32>::new());
        assert_eq!(convex_hull_indices(&[[2.0, 3.0]]), vec![0]);
        assert_eq!(convex_hull_indices(&[[2.0, 3.0], [2.0, 3.0]]), vec![0]);
        assert_eq!(convex_hull_indices(&[[1.0, 1.0], [0.0, 0.0], [2.0, 2.0]]), vec![1, 2]);
        assert_eq!(convex_hull_indices(&[[f64::NAN, 0.0], [0.0, 0.0]]), vec![1]);
    }
}

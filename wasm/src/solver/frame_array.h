// Duet solver - whole-take arrays that come uninitialised. A 10-minute take's frames x vertices
// x 3 doubles are 24 MB; zeroing or copying one before a run touched every page before the
// playhead's first window (the targets' two arrays 15-17 ms natively, the Lv0 preview 8-18 ms),
// though the run writes each frame before it reads it (FrameTargets, multiresolution.cpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace duet {

// std::allocator, but resize() default-initialises (leaves doubles as they are) instead of zeroing.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
using FrameArray = std::vector<double, UninitialisedAllocator<double>>;

}  // namespace duet

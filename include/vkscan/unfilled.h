// vkscan::Unfilled, an allocator whose resize() leaves new elements
// unwritten, and Values, the vector of one that every per-pixel image of the
// API is: each is sized, then each element written once (value-initialising
// a 1080p image first, then writing it, took as long again). Reading an
// element before it is written is undefined, as for any uninitialised value.
#pragma once
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace vkscan {

template <class T>
struct Unfilled : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = Unfilled<U>;
  };
  Unfilled() = default;
  template <class U>
  Unfilled(const Unfilled<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zeros for a float
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using Values = std::vector<T, Unfilled<T>>;

}  // namespace vkscan

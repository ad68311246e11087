// Storage for the large streamed arrays (block ILU factors, the Krylov
// operator's float Jacobian and its residue): bfloat16 values, and an
// allocator that leaves trivial elements uninitialized.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>

namespace sdeu {

// bfloat16: the upper half of a float, rounded to nearest even
struct Bf16 {
  std::uint16_t bits; // left uninitialized by default (a factor buffer is allocated, then written)
  Bf16() = default;
  explicit Bf16(double d) {
    const float f = float(d);
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u += 0x7FFFu + ((u >> 16) & 1u);
    bits = std::uint16_t(u >> 16);
  }
  explicit operator double() const {
    const std::uint32_t u = std::uint32_t(bits) << 16;
    float f;
    std::memcpy(&f, &u, 4);
    return double(f);
  }
};

// An allocator whose resize() leaves trivial elements uninitialized: a
// buffer of hundreds of MB is then not written twice, and pages never
// written are never faulted in (on a virtual machine each first touch of a
// page costs as much as streaming it a dozen times).
template <class T> struct DefaultInit : std::allocator<T> {
  template <class U> struct rebind { using other = DefaultInit<U>; };
  DefaultInit() = default;
  template <class U> DefaultInit(const DefaultInit<U> &) noexcept {}
  template <class U> void construct(U *p) noexcept(std::is_nothrow_default_constructible_v<U>) { ::new (static_cast<void *>(p)) U; }
  template <class U, class... A> void construct(U *p, A &&...a) { ::new (static_cast<void *>(p)) U(std::forward<A>(a)...); }
};

} // namespace sdeu

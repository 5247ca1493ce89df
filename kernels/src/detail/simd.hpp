#pragma once
// Portable SIMD vectors for rcnav's kernels, built on the GCC/Clang vector extension.
//
// Why not intrinsics everywhere: the same source must compile for plain x86-64 (SSE2) and
// for -march=native (AVX-512). The vector width follows the instruction set the translation
// unit is compiled for, so one vector is one hardware register and accumulators do not spill.
//
// Determinism: kernels compute every output element with the same lane arithmetic whatever
// its position, block or thread. Tails use zero-padded partial loads, not a scalar path.
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace rcnav::kernels::detail {

#if defined(__AVX512F__)
inline constexpr int kVectorBytes = 64;
inline constexpr int kVectorRegisters = 32;
#elif defined(__AVX__)
inline constexpr int kVectorBytes = 32;
inline constexpr int kVectorRegisters = 16;
#else
inline constexpr int kVectorBytes = 16;
inline constexpr int kVectorRegisters = 16;
#endif

template <class T>
struct Simd;

template <>
struct Simd<double> {
  typedef double V __attribute__((vector_size(kVectorBytes)));
  typedef std::int64_t I __attribute__((vector_size(kVectorBytes)));  // same lane count
  static constexpr int L = kVectorBytes / 8;
};

template <>
struct Simd<float> {
  typedef float V __attribute__((vector_size(kVectorBytes)));
  typedef std::int32_t I __attribute__((vector_size(kVectorBytes)));
  static constexpr int L = kVectorBytes / 4;
};

template <class T>
using Vec = typename Simd<T>::V;
template <class T>
using IVec = typename Simd<T>::I;
template <class T>
inline constexpr int kLanes = Simd<T>::L;

// s + a * b rounded as the vector kernels round `acc += w * x`: one fused multiply-add where
// the target has FMA (GCC contracts the vector expression there), else a multiply and an add.
// Spelled out for scalar loops because GCC may vectorise their products on their own and then
// add them unfused: the single-column gather then rounded differently from the batched
// broadcast (narrow dense Win, 11 inputs: 715 of 2,000 outputs differed in the last bit).
template <class T>
inline T multiply_add(T a, T b, T s) noexcept {
#if defined(__FMA__)
  return std::fma(a, b, s);
#else
  return s + a * b;
#endif
}

// Unaligned full load / store.
template <class T>
inline Vec<T> load(const T* p) noexcept {
  Vec<T> v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
template <class T>
inline void store(T* p, Vec<T> v) noexcept {
  std::memcpy(p, &v, sizeof(v));
}

// The first `count` lanes from p (0 < count <= L), other lanes zero; never reads past p+count.
template <class T>
inline Vec<T> load_partial(const T* p, int count) noexcept {
#if defined(__AVX512F__)
  const auto mask = static_cast<__mmask16>((1u << count) - 1u);
  if constexpr (sizeof(T) == 8)
    return (Vec<T>)_mm512_mask_loadu_pd(_mm512_setzero_pd(), static_cast<__mmask8>(mask), p);
  else
    return (Vec<T>)_mm512_mask_loadu_ps(_mm512_setzero_ps(), mask, p);
#else
  T buffer[kLanes<T>] = {};
  for (int i = 0; i < count; ++i) buffer[i] = p[i];
  return load<T>(buffer);
#endif
}

// Stores the first `count` lanes of v to p (0 < count <= L).
template <class T>
inline void store_partial(T* p, Vec<T> v, int count) noexcept {
#if defined(__AVX512F__)
  const auto mask = static_cast<__mmask16>((1u << count) - 1u);
  if constexpr (sizeof(T) == 8)
    _mm512_mask_storeu_pd(p, static_cast<__mmask8>(mask), (__m512d)v);
  else
    _mm512_mask_storeu_ps(p, mask, (__m512)v);
#else
  T buffer[kLanes<T>];
  store<T>(buffer, v);
  for (int i = 0; i < count; ++i) p[i] = buffer[i];
#endif
}

// Makes the compiler hold v in a register. Without it GCC re-reads a tile's row of W from
// memory once per column (as an FMA memory operand): 28 loads per 24 FMAs, and the dense
// kernel runs at 60 instead of 80 GFLOP/s per core (measured, n = 600, B = 32).
template <class V>
inline void keep_in_register(V& v) noexcept {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#if defined(__AVX512F__)
  asm("" : "+v"(v));
#else
  asm("" : "+x"(v));
#endif
#else
  (void)v;
#endif
}

template <class T>
inline Vec<T> broadcast(T x) noexcept {
  return Vec<T>{} + x;
}

// Sum of the lanes by a fixed pairwise tree (lane i with lane i + L/2, and so on).
template <class T>
inline T horizontal_sum(Vec<T> v) noexcept {
  T t[kLanes<T>];
  store<T>(t, v);
  for (int width = kLanes<T> / 2; width >= 1; width /= 2)
    for (int i = 0; i < width; ++i) t[i] += t[i + width];
  return t[0];
}

}  // namespace rcnav::kernels::detail

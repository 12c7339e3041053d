#pragma once
// Hot kernels are compiled three times, for baseline x86-64 (SSE2), x86-64-v3 (AVX2, FMA) and x86-64-v4
// (AVX-512), and the loader picks the best one the CPU has (GCC function multi-versioning). The release
// build stays portable to any x86-64 machine, and -ffp-contract=off (CMakeLists.txt) keeps every version
// bit-identical: no fused multiply-adds, and IEEE sqrt and division are correctly rounded in every lane.
// Other compilers and CPUs get the plain function.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(HOTBED_NO_CLONES)
#define HOTBED_SIMD_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define HOTBED_SIMD_CLONES
#endif

#include <cstddef>
#include <cstring>

namespace hotbed {

// Four floats as one SSE register (GCC/Clang vector extension), with unaligned loads and stores.
using Float4 = float __attribute__((vector_size(16)));
inline Float4 load4(const float* p) {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store4(float* p, Float4 v) { std::memcpy(p, &v, sizeof v); }

// sum a[i] b[i], i < n (vectorized: the order of the sum is the compiler's, the same on every call).
template <class T>
T dot(const T* a, const T* b, std::size_t n) {
    T s = T(0);
#pragma omp simd reduction(+ : s)
    for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
}

}  // namespace hotbed

#pragma once
// Small functions called per face in the hot loops (fluxes, limiters) must be inlined into the
// templated residual kernel; GCC's heuristics otherwise leave some as calls (seen in callgrind).
#if defined(__GNUC__)
#define CFD_INLINE inline __attribute__((always_inline))
#else
#define CFD_INLINE inline
#endif

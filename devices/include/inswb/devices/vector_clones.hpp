#pragma once
// Runtime dispatch for the few loops that carry the Allan computation and the alignment's
// running median: GCC compiles an AVX-512
// (x86-64-v4), an AVX2 (x86-64-v3) and a baseline clone and picks one when the program loads, so
// the default build stays portable and still uses the machine's vector width. INSWB_NATIVE builds
// (-march=native) and other compilers get the plain function. A library that uses it defines
// INSWB_VECTOR_DISPATCH for itself (CMake option of the same name).
#if defined(INSWB_VECTOR_DISPATCH) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define INSWB_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define INSWB_VECTOR_CLONES
#endif

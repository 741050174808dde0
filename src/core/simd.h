/* simd.h: private to src/core: EM_SIMD_CLONES gives a hot batch function
 * an AVX2 clone beside the baseline x86-64 one, chosen when the program
 * loads (ifunc), so one binary runs everywhere and vectorises 4 doubles
 * wide where it can. The clones do the same IEEE operations (ISO C mode
 * contracts no multiply-adds), so results are the same bits. Put it on
 * a static function called by the exported one: clang 14 gives the
 * dispatcher its own symbol name, so other files could not link to a
 * cloned exported function. */
#ifndef ENVMAP_SIMD_H
#define ENVMAP_SIMD_H

#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#define EM_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define EM_SIMD_CLONES
#endif

#endif

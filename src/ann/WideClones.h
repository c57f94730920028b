#pragma once
// MVR_WIDE_CLONES: compile a hot loop twice, for AVX2 (x86-64-v3) and the baseline (SSE2), and
// pick the clone when the program loads. Files using it are built -O3 -ffp-contract=off (see
// CMakeLists.txt) so neither clone fuses multiply-adds: distances stay ExactIndex's bit for bit.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MVR_WIDE_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MVR_WIDE_CLONES
#endif

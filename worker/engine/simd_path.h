#pragma once
// Which implementation of the contact-pair kernel, and of the particle
// sweeps that follow its path, runs (docs/model.md "Contact kernel and
// threads"). One portable binary: the AVX2 and AVX-512 code is compiled
// with GCC target pragmas and chosen at run time from what the CPU reports.
// All paths perform the same IEEE operations in the same order per pair or
// particle and sum per-pair energies in the same order, so they give the
// same bits; the choice is a matter of speed only.
//
//   plain     the portable C++ kernel (the only path off x86-64)
//   baseline  the same kernel on x86-64 (SSE2, any x86-64 CPU)
//   avx2      4 pairs or particles per instruction (contiguous loads and
//             permutations where the list's order allows, else gathers)
//   avx512    8 per instruction (likewise, with AVX-512F masks)
//
// The environment variable RHEO_SIMD (baseline|avx2|avx512, or plain off
// x86-64) forces a path, for tests and benchmarks; unset or "auto", the
// widest path the CPU supports is used.

#include <string>
#include <vector>

namespace rheo::engine {

enum class SimdPath { plain, baseline, avx2, avx512 };

const char* to_string(SimdPath p);
// The paths this CPU can run, narrowest first.
std::vector<SimdPath> supported_simd_paths();
// The widest supported path.
SimdPath best_simd_path();
// A path by name ("auto" is the widest supported). Throws
// std::invalid_argument with a one-line message naming the allowed values if
// the name is unknown or the CPU lacks the instructions.
SimdPath simd_path_from_name(const std::string& name);
// RHEO_SIMD if set (validated as above), else the widest supported path.
SimdPath default_simd_path();

}  // namespace rheo::engine

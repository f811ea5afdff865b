#include "worker/engine/simd_path.h"

#include <cstdlib>
#include <stdexcept>

namespace rheo::engine {

const char* to_string(SimdPath p) {
  switch (p) {
    case SimdPath::plain: return "plain";
    case SimdPath::baseline: return "baseline";
    case SimdPath::avx2: return "avx2";
    case SimdPath::avx512: return "avx512";
  }
  return "plain";
}

std::vector<SimdPath> supported_simd_paths() {
#if defined(__x86_64__)
  std::vector<SimdPath> v{SimdPath::baseline};
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) v.push_back(SimdPath::avx2);
  if (__builtin_cpu_supports("avx512f")) v.push_back(SimdPath::avx512);
  return v;
#else
  return {SimdPath::plain};
#endif
}

SimdPath best_simd_path() { return supported_simd_paths().back(); }

SimdPath simd_path_from_name(const std::string& name) {
  const auto paths = supported_simd_paths();
  if (name == "auto") return paths.back();
  std::string allowed;
  for (SimdPath p : paths) {
    if (name == to_string(p)) return p;
    allowed += (allowed.empty() ? "" : ", ") + std::string(to_string(p));
  }
  throw std::invalid_argument("RHEO_SIMD: '" + name + "' is not a kernel path this CPU runs (auto, " + allowed + ")");
}

SimdPath default_simd_path() {
  const char* env = std::getenv("RHEO_SIMD");
  if (env == nullptr || *env == '\0') return best_simd_path();
  return simd_path_from_name(env);
}

}  // namespace rheo::engine

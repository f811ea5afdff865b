#pragma once
// The partner windows of one vector of the pair kernel (pair_kernel.h), in
// a header of its own because the vector traits (simd_traits_*.inc) read
// them and every file that includes the traits includes this.

#include <cstdint>

namespace rheo::engine {

// Where the partners of one vector of W consecutive pairs lie: within the
// W particles from lo and the W up to hi (the least and largest partner),
// lane l taking position lane[l] of the first (0 .. W-1) or of the second
// (W .. 2W-1). lo < 0: not within two such windows (the kernel gathers).
// They depend only on the list, so they are found once per list build
// (find_partner_windows) instead of once per vector and step, which takes a
// reduction off the start of every vector's dependency chain.
struct PartnerWindows {
  std::int32_t lo = -1, hi = 0;
  std::uint8_t lane[8] = {};
};

}  // namespace rheo::engine

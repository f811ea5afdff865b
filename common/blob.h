#pragma once
// A binary blob: a checkpoint as the runner writes it, as the protocol carries
// it (the optional last frame) and as the store keeps it. One type for all
// three, so a blob passes through unchanged and uncopied between them.

#include <cstdint>
#include <vector>

namespace rheo {

using Blob = std::vector<std::uint8_t>;

}  // namespace rheo

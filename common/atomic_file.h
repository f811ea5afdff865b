#pragma once
// Writing a file so that a reader (or a crash) never sees half of it: the
// bytes go to PATH.tmp, which is written, flushed to disk (fsync, unless
// `durable` is false) and closed, each step checked, and only then renamed
// onto PATH. Any failure leaves PATH as it was, removes PATH.tmp and says
// what failed. Without the fsync the file still survives the process being
// killed (the rename is atomic and the kernel has the bytes), not a power
// loss: right for checkpoints written every few seconds, where an fsync
// (50 to 150 ms on a busy disk) would be most of their cost.

#include <cstddef>
#include <string>

namespace rheo {

// True when PATH now holds exactly the bytes; false with `error` set to a
// one-line reason ("write: No space left on device", "close: ...").
bool write_file_atomically(const std::string& path, const void* data, std::size_t size, std::string* error = nullptr,
                           bool durable = true);

}  // namespace rheo

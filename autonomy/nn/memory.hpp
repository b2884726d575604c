#pragma once
// Keeps freed tensor memory in the process for reuse. A training step frees and reallocates
// megabytes of activations and gradients; by default glibc serves such blocks with mmap and
// returns them (and the top of the heap) to the kernel on free, so every step pays page faults
// and kernel zeroing again. Training entry points call this once; it changes no result.
namespace mite::nn {

void retain_freed_memory();

}  // namespace mite::nn

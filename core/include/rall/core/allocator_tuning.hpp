#pragma once
// Process-wide allocator settings for the measurement model's large temporaries.
//
// Every frame allocates tens of MB of activations and the (n, H, W) difference tensor. glibc
// serves blocks that large with mmap and returns them to the kernel on free, so each frame pays
// for faulting fresh zeroed pages in again: the `quick` model took 3.7x as long at 1 thread and
// 1.9x at 2 (bench/README.md, "Allocator"). keep_freed_memory_for_reuse() makes glibc serve them
// from its heap and keep freed memory for the next frame. Call it first thing in main(); the
// environment variable RALL_SYSTEM_MALLOC=1 leaves glibc's defaults (for the comparison).
namespace rall::core {

// Returns whether the settings were applied (false: RALL_SYSTEM_MALLOC set, or not glibc).
bool keep_freed_memory_for_reuse();

}  // namespace rall::core

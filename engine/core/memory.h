#pragma once
// Process-wide allocator settings for a real-time loop.

namespace mt {

// Keeps memory the process frees for reuse instead of returning it to the
// operating system at once. Every frame allocates and frees the same
// buffers (OpenCV's temporaries among them); with glibc's defaults the top
// of the heap is trimmed after each frame and its pages fault back in on the
// next, which measured as much as the low-resolution pass itself
// (detector_bench: 0.4 ms of 3.2 ms a camera frame). Call once at start-up,
// before threads start; a no-op where the C library has no such settings.
void KeepFreedMemory();

}  // namespace mt

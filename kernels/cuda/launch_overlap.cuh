// Programmatic dependent launch (sm_90): a kernel launched with
// cudaLaunchAttributeProgrammaticStreamSerialization may start before the kernel ahead of it in
// the stream ends, once every block of that kernel has let it; it then does its independent work
// (loads of inputs the earlier kernel does not write) and waits for that kernel's results. For a
// kernel launched without the attribute both calls return at once.
#pragma once

namespace hvc::cuda {

// Lets the next kernel in the stream be scheduled now (it still waits for this one's results
// where it reads them).
__device__ inline void let_next_launch_start() {
#if defined(__CUDA_ARCH__) && __CUDA_ARCH__ >= 900
  cudaTriggerProgrammaticLaunchCompletion();
#endif
}

// Waits until the kernel ahead of this one in the stream has ended and its writes are visible.
__device__ inline void wait_for_previous_launch() {
#if defined(__CUDA_ARCH__) && __CUDA_ARCH__ >= 900
  cudaGridDependencySynchronize();
#endif
}

}  // namespace hvc::cuda

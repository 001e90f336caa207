// The one portability header: HVC_HD marks functions compiled for host and device.
// No other file tests __CUDACC__ or __CUDA_ARCH__.
#pragma once

#if defined(__CUDACC__)
#define HVC_HD __host__ __device__
#define HVC_DEVICE_CODE 1
#else
#define HVC_HD
#define HVC_DEVICE_CODE 0
#endif

// Unrolls the loop that follows in device code (small fixed trip counts whose arrays must stay
// in registers); host compilers, nvcc's host pass included, decide for themselves.
#if defined(__CUDA_ARCH__)
#define HVC_UNROLL _Pragma("unroll")
#else
#define HVC_UNROLL
#endif

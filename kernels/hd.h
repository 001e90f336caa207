// The one portability header: HVC_HD marks functions compiled for host and device.
// No other file tests __CUDACC__.
#pragma once

#if defined(__CUDACC__)
#define HVC_HD __host__ __device__
#define HVC_DEVICE_CODE 1
#else
#define HVC_HD
#define HVC_DEVICE_CODE 0
#endif

// Turns a failed CUDA runtime call into a Status naming the expression, file, line and CUDA's
// own message; it ends the request, not the process. Included by .cu files only.
#pragma once

#include <cuda_runtime.h>

#include <string>

#include "core/util/status.h"

#define HVC_CUDA_RETURN_IF_ERROR(expr)                                                   \
  do {                                                                                   \
    const cudaError_t hvc_cuda_err_ = (expr);                                            \
    if (hvc_cuda_err_ != cudaSuccess) {                                                  \
      return ::hvc::internal_error(std::string(#expr) + " failed at " + __FILE__ + ":" + \
                                   std::to_string(__LINE__) + ": " +                     \
                                   cudaGetErrorString(hvc_cuda_err_));                   \
    }                                                                                    \
  } while (0)

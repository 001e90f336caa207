# hvcast::kernels: per-sample math written once for host and device (HVC_HD), plus the CUDA
# kernels (.cuh) that wrap it. Header-only: the backends in core/ compile it.
add_library(hvcast_kernels INTERFACE)
add_library(hvcast::kernels ALIAS hvcast_kernels)
target_include_directories(hvcast_kernels INTERFACE "${PROJECT_SOURCE_DIR}")
target_compile_features(hvcast_kernels INTERFACE cxx_std_20)

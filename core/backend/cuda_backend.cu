#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <iterator>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <type_traits>

#include "core/backend/backend.h"
#include "core/backend/cuda_check.h"
#include "core/backend/nvjpeg_library.h"
#include "kernels/cuda/distance_transform.cuh"
#include "kernels/cuda/light_sweep.cuh"
#include "kernels/cuda/motion_warp.cuh"
#include "kernels/cuda/render.cuh"
#include "kernels/cuda/sample_points.cuh"
#include "kernels/cuda/voxel_thread.cuh"
#include "kernels/cuda/yuv420.cuh"
#include "kernels/render/stored_gradient.h"
#include "kernels/sdf/node_ops.h"

namespace hvc {
namespace {

// Small host arrays bound for a stream (a time change's atoms, a scene's primitives) pass through
// pinned memory: a copy from pageable memory may first wait for the stream's earlier work, so the
// host could not queue a time change's operations while the device runs the ones before. A chunk
// is used again once the copy that last read it is done (its event); at most kMaxChunks are kept.
class PinnedUploads {
 public:
  PinnedUploads() = default;
  PinnedUploads(const PinnedUploads&) = delete;
  PinnedUploads& operator=(const PinnedUploads&) = delete;
  ~PinnedUploads() {
    for (Chunk& c : chunks_) release(c);
  }
  // Queues the copy of `bytes` from `host` to `device` on `stream`; `host` may go on return.
  Status upload(void* device, const void* host, std::size_t bytes, cudaStream_t stream) {
    if (bytes == 0) return ok_status();
    HVC_ASSIGN_OR_RETURN(Chunk * c, chunk_for(bytes));
    std::memcpy(c->host, host, bytes);
    HVC_CUDA_RETURN_IF_ERROR(
        cudaMemcpyAsync(device, c->host, bytes, cudaMemcpyHostToDevice, stream));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(c->done, stream));
    return ok_status();
  }

 private:
  static constexpr std::size_t kMaxChunks = 16, kChunkBytes = 64 * 1024;
  struct Chunk {
    void* host = nullptr;
    std::size_t capacity = 0;
    cudaEvent_t done = nullptr;  // recorded after the copy that last read the chunk
  };
  static bool copy_done(const Chunk& c) {
    const cudaError_t q = cudaEventQuery(c.done);
    // "Not ready" is an answer, not an error: it must not stay behind as the last error, which
    // the checks after later kernel launches read.
    if (q == cudaErrorNotReady && cudaPeekAtLastError() == cudaErrorNotReady) {
      (void)cudaGetLastError();
    }
    return q == cudaSuccess;
  }
  static void release(Chunk& c) {
    if (c.done) cudaEventDestroy(c.done);
    if (c.host) cudaFreeHost(c.host);
    c = Chunk{};
  }
  static Status allocate(Chunk& c, std::size_t bytes) {
    c.capacity = std::max(bytes, kChunkBytes);
    HVC_CUDA_RETURN_IF_ERROR(cudaMallocHost(&c.host, c.capacity));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreateWithFlags(&c.done, cudaEventDisableTiming));
    return ok_status();
  }
  // A chunk of at least `bytes` that no copy reads any more, moved to the back (the list runs
  // from the least recently used).
  StatusOr<Chunk*> chunk_for(std::size_t bytes) {
    auto use = [&](std::list<Chunk>::iterator it) {
      chunks_.splice(chunks_.end(), chunks_, it);
      return &chunks_.back();
    };
    for (auto it = chunks_.begin(); it != chunks_.end(); ++it) {
      if (it->capacity >= bytes && copy_done(*it)) return use(it);
    }
    if (chunks_.size() >= kMaxChunks) {  // every one in flight: wait for the least recent
      Chunk& oldest = chunks_.front();
      HVC_CUDA_RETURN_IF_ERROR(cudaEventSynchronize(oldest.done));
      if (oldest.capacity >= bytes) return use(chunks_.begin());
      release(oldest);
      chunks_.pop_front();
    }
    Chunk c;
    const Status made = allocate(c, bytes);
    if (!made.ok()) {
      release(c);
      return made;
    }
    chunks_.push_back(c);
    return &chunks_.back();
  }
  std::list<Chunk> chunks_;
};

class CudaVolume;

// What an open node batch (Backend::begin_node_batch) defers until its graph is launched: the
// frees of device memory (a free on the capturing stream would be captured too), and the ready
// events of the volumes it made (recorded after the launch, or the volumes failed).
struct NodeCapture {
  std::vector<void*> frees;
  std::vector<CudaVolume*> made;
};

// The stream every node operation runs on, in order, with the lock that keeps one thread's
// enqueues (and the light sweep's graph capture) from interleaving with another's, and the
// events that time the last operation. Node volumes made on it hold it, so it outlives them.
//
// While a node batch is open the stream is capturing: its kernels become the batch's graph, and
// what is not a kernel goes elsewhere, so that the graph holds kernels alone (which an update
// can change) and no memory node. Allocations and uploads run at once on the setup stream, which
// the graph's launch waits for; frees wait for the launch (capture).
struct NodeStream {
  int device = 0;  // the CUDA device ordinal the backend owns
  cudaStream_t stream = nullptr;
  cudaStream_t setup = nullptr;  // an open batch's allocations and uploads
  cudaEvent_t begin = nullptr, end = nullptr;
  cudaEvent_t setup_done = nullptr;  // recorded on setup before a batch's graph is launched
  bool timed = false;                // begin and end were recorded around an operation or a batch
  PinnedUploads uploads;             // small host arrays for the stream
  NodeCapture* capture = nullptr;    // the open batch's, null where none is open
  // Recursive: a volume dropped while an operation holds the lock frees its memory on the
  // stream from the same thread.
  std::recursive_mutex mutex;
  ~NodeStream() {
    for (cudaEvent_t e : {begin, end, setup_done})
      if (e) cudaEventDestroy(e);
    for (cudaStream_t s : {stream, setup})
      if (s) cudaStreamDestroy(s);
  }
  // Non-blocking: a capturing stream that synchronised implicitly with the legacy default
  // stream would make other threads' work on that stream fail during the capture.
  Status create() {
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamCreateWithFlags(&setup, cudaStreamNonBlocking));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreate(&begin));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreate(&end));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreateWithFlags(&setup_done, cudaEventDisableTiming));
    return ok_status();
  }
  // The operations' pieces, with the lock held.
  bool capturing() const { return capture != nullptr; }
  // Where copies to the device are queued: the setup stream while a batch captures.
  cudaStream_t copy_stream() const { return capturing() ? setup : stream; }
  // Device memory from the pool, in stream order.
  Status allocate(void** p, std::size_t bytes) {
    HVC_CUDA_RETURN_IF_ERROR(cudaMallocAsync(p, std::max<std::size_t>(bytes, 1), copy_stream()));
    return ok_status();
  }
  void release(void* p) {
    if (p == nullptr) return;
    if (capturing()) {
      capture->frees.push_back(p);
    } else {
      cudaFreeAsync(p, stream);
    }
  }
  // Work queued on `stream` waits for what the setup stream holds.
  Status wait_for_setup() {
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(setup_done, setup));
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamWaitEvent(stream, setup_done, 0));
    return ok_status();
  }
};
// Holds the node stream and makes its device current on the calling thread: the device is
// per thread in CUDA, and a server with several GPUs calls each backend from any worker.
class NodeLock {
 public:
  explicit NodeLock(NodeStream& node) : lock_(node.mutex) { cudaSetDevice(node.device); }

 private:
  std::lock_guard<std::recursive_mutex> lock_;
};

// Device memory of one operation, allocated and freed in the stream's order (the memory pool
// reuses it; nothing waits): freed once the work queued before the free is done. On the node
// stream (NodeStream's allocate and release, so a batch defers the free), or on another stream.
template <typename T>
struct StreamBuffer {
  explicit StreamBuffer(NodeStream& n) : node(&n) {}
  explicit StreamBuffer(cudaStream_t s) : stream(s) {}
  StreamBuffer(const StreamBuffer&) = delete;
  StreamBuffer& operator=(const StreamBuffer&) = delete;
  ~StreamBuffer() {
    if (ptr == nullptr) return;
    if (node != nullptr) {
      node->release(ptr);
    } else {
      cudaFreeAsync(ptr, stream);
    }
  }
  Status allocate(std::size_t count) {
    void* p = nullptr;
    const std::size_t bytes = std::max<std::size_t>(count, 1) * sizeof(T);
    if (node != nullptr) {
      HVC_RETURN_IF_ERROR(node->allocate(&p, bytes));
    } else {
      HVC_CUDA_RETURN_IF_ERROR(cudaMallocAsync(&p, bytes, stream));
    }
    ptr = static_cast<T*>(p);
    return ok_status();
  }
  // From pageable memory: the copy is staged before the call returns, so `host` may go.
  Status upload(const T* host, std::size_t count) {
    HVC_RETURN_IF_ERROR(allocate(count));
    if (count > 0) {
      HVC_CUDA_RETURN_IF_ERROR(
          cudaMemcpyAsync(ptr, host, count * sizeof(T), cudaMemcpyHostToDevice, copy_stream()));
    }
    return ok_status();
  }
  // A small array through pinned memory, without waiting for the stream.
  Status upload(const T* host, std::size_t count, PinnedUploads& via) {
    HVC_RETURN_IF_ERROR(allocate(count));
    return via.upload(ptr, host, count * sizeof(T), copy_stream());
  }
  cudaStream_t copy_stream() const { return node != nullptr ? node->copy_stream() : stream; }
  T* ptr = nullptr;
  NodeStream* node = nullptr;
  cudaStream_t stream = nullptr;
};

// A node volume resident on the device: made on the node stream and read there by later
// operations (in stream order) and by renders (after ready); freed in stream order.
class CudaVolume final : public VolumeStorage {
 public:
  CudaVolume(std::shared_ptr<NodeStream> node, float* data) : node_(std::move(node)), data_(data) {}
  ~CudaVolume() override {
    NodeLock lock(*node_);
    if (node_->capturing()) {  // dropped inside the batch that made it (an intermediate result)
      auto& made = node_->capture->made;
      made.erase(std::remove(made.begin(), made.end(), this), made.end());
    }
    if (ready_) cudaEventDestroy(ready_);
    node_->release(data_);
  }
  Status download(float* host, std::size_t count) const override {
    NodeLock lock(*node_);
    if (pending_.load()) return not_made_yet();
    HVC_RETURN_IF_ERROR(failure_);
    if (node_->capturing()) {
      return failed_precondition(
          "a resident volume was read inside an open node batch; submit the batch first");
    }
    // To pageable memory: returns once the copy (and the stream's work before it) is done.
    HVC_CUDA_RETURN_IF_ERROR(
        cudaMemcpyAsync(host, data_, count * sizeof(float), cudaMemcpyDeviceToHost, node_->stream));
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(node_->stream));
    return ok_status();
  }
  Status wait() const override {
    if (pending_.load()) return not_made_yet();
    HVC_RETURN_IF_ERROR(failure_);
    HVC_CUDA_RETURN_IF_ERROR(cudaEventSynchronize(ready_));
    return ok_status();
  }
  // After the kernels that fill it were queued; in an open batch, its event is recorded when the
  // batch's graph is launched (record_ready) or the volume fails.
  Status mark_ready() {
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreateWithFlags(&ready_, cudaEventDisableTiming));
    if (node_->capturing()) {
      node_->capture->made.push_back(this);
      pending_ = true;
      return ok_status();
    }
    return record_ready();
  }
  Status record_ready() {
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(ready_, node_->stream));
    pending_ = false;
    return ok_status();
  }
  // Never made (its batch failed or was dropped): what reads it gets `why`.
  void fail(Status why) {
    static_cast<void>(failure_ = std::move(why));
    pending_ = false;
  }
  float* data() const { return data_; }
  const NodeStream* node() const { return node_.get(); }

 private:
  std::shared_ptr<NodeStream> node_;
  float* data_;
  cudaEvent_t ready_ = nullptr;
  // Made in a batch not yet submitted: nothing is queued that makes it, so a wait now would
  // return at once (a recorded event has not been recorded yet).
  std::atomic<bool> pending_{false};
  Status failure_;  // set before pending_ is cleared, read after it is seen clear
  static Status not_made_yet() {
    return failed_precondition(
        "a resident volume was read before the node batch that makes it was submitted");
  }
};

// The device copy of `v` where it is resident on `node`'s backend, else null.
const CudaVolume* resident_on(const NodeVolume& v, const NodeStream* node) {
  const auto* c = dynamic_cast<const CudaVolume*>(v.resident());
  return c != nullptr && c->node() == node ? c : nullptr;
}

dim3 voxel_blocks(GridDims d, dim3 block) {
  return dim3((d.nx + block.x - 1) / block.x, (d.ny + block.y - 1) / block.y,
              (d.nz + block.z - 1) / block.z);
}

// Runs a node's voxel body over the grid on `stream`, a thread per voxel, into out (the CPU
// backend's for_each_voxel does the same on its threads); a vector-valued body goes into three
// outputs, its x, y and z.
template <typename Body, typename... T>
Status for_each_voxel(cudaStream_t stream, GridDims d, const Body& body, T*... out) {
  if (d.count() == 0) return ok_status();
  const dim3 block(8, 8, 4);
  cuda::for_each_voxel_kernel<<<voxel_blocks(d, block), block, 0, stream>>>(d, body, out...);
  HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
  return ok_status();
}

// A node volume on the device: its values in global memory, and where textures are on, the same
// values in a 3D array behind a texture object.
struct DeviceVolume {
  const float* data = nullptr;
  unsigned long long texture = 0;
};

// Device copies of node volumes, kept while the host volume lives: node volumes are immutable
// and shared by pointer, so a volume uploaded once serves every frame until the evaluator drops
// it (a new time, an eviction). Expired entries are freed at the next lookup.
class DeviceVolumeCache {
 public:
  DeviceVolumeCache(bool textures, bool half_texels, const NodeStream* node)
      : textures_(textures), half_texels_(half_texels), node_(node) {}
  ~DeviceVolumeCache() {
    for (auto& [key, e] : entries_) release(e);
  }
  StatusOr<DeviceVolume> device_copy(const std::shared_ptr<const NodeVolume>& volume) {
    purge_expired();
    auto it = entries_.find(volume.get());
    if (it != entries_.end()) return it->second.view();
    Entry e{volume, nullptr, nullptr, 0, false};
    const Status made = copy_of(*volume, e);
    if (!made.ok()) {
      release(e);
      return made;
    }
    entries_[volume.get()] = e;
    return e.view();
  }

 private:
  struct Entry {
    std::weak_ptr<const NodeVolume> owner;
    float* data;
    cudaArray_t array;
    cudaTextureObject_t texture;
    bool borrowed;  // data is the resident volume's own
    DeviceVolume view() const { return {data, static_cast<unsigned long long>(texture)}; }
  };
  Status copy_of(const NodeVolume& volume, Entry& e) {
    if (const CudaVolume* resident = resident_on(volume, node_)) {
      // Made by a node operation: read where it is, once that work is done.
      HVC_RETURN_IF_ERROR(resident->wait());
      e.data = resident->data();
      e.borrowed = true;
    } else {
      HVC_CUDA_RETURN_IF_ERROR(cudaMalloc(&e.data, volume.bytes()));
      HVC_CUDA_RETURN_IF_ERROR(
          cudaMemcpy(e.data, volume.values().data(), volume.bytes(), cudaMemcpyHostToDevice));
    }
    if (textures_) HVC_RETURN_IF_ERROR(make_texture(volume, half_texels_, e));
    // cudaMemcpy from pageable memory may return before its DMA lands; renders read the copies
    // from their own non-blocking streams, so wait for them here (once per volume).
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(nullptr));
    return ok_status();
  }
  static Status make_texture(const NodeVolume& volume, bool half_texels, Entry& e) {
    // From the device copy just made (or borrowed), on the legacy stream, which the caller
    // synchronises.
    const GridDims d = volume.layout.dims;
    const cudaExtent extent = make_cudaExtent(d.nx, d.ny, d.nz);
    const cudaChannelFormatDesc format =
        half_texels ? cudaCreateChannelDescHalf() : cudaCreateChannelDesc<float>();
    HVC_CUDA_RETURN_IF_ERROR(cudaMalloc3DArray(&e.array, &format, extent));
    StreamBuffer<__half> halves(nullptr);  // the values rounded to 16 bits, for the array's copy
    if (half_texels) {
      HVC_RETURN_IF_ERROR(halves.allocate(d.count()));
      HVC_RETURN_IF_ERROR(for_each_voxel(nullptr, d, cuda::HalfTexelOf{e.data, d}, halves.ptr));
    }
    cudaMemcpy3DParms copy{};
    copy.srcPtr = half_texels ? make_cudaPitchedPtr(halves.ptr, d.nx * sizeof(__half), d.nx, d.ny)
                              : make_cudaPitchedPtr(e.data, d.nx * sizeof(float), d.nx, d.ny);
    copy.dstArray = e.array;
    copy.extent = extent;
    copy.kind = cudaMemcpyDeviceToDevice;
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpy3D(&copy));
    cudaResourceDesc resource{};
    resource.resType = cudaResourceTypeArray;
    resource.res.array.array = e.array;
    cudaTextureDesc sampling{};
    for (int a = 0; a < 3; ++a) sampling.addressMode[a] = cudaAddressModeClamp;
    sampling.filterMode = cudaFilterModeLinear;
    sampling.readMode = cudaReadModeElementType;
    sampling.normalizedCoords = 0;
    HVC_CUDA_RETURN_IF_ERROR(cudaCreateTextureObject(&e.texture, &resource, &sampling, nullptr));
    return ok_status();
  }
  static void release(Entry& e) {
    if (e.texture != 0) cudaDestroyTextureObject(e.texture);
    if (e.array != nullptr) cudaFreeArray(e.array);
    if (e.data != nullptr && !e.borrowed) cudaFree(e.data);
    e = Entry{};
  }
  void purge_expired() {
    for (auto it = entries_.begin(); it != entries_.end();) {
      if (it->second.owner.expired()) {
        release(it->second);
        it = entries_.erase(it);
      } else {
        ++it;
      }
    }
  }
  bool textures_;
  bool half_texels_;
  const NodeStream* node_;  // the backend's: volumes resident there are borrowed
  std::map<const NodeVolume*, Entry> entries_;
};

// Executable graphs by shape: a graph of a shape seen before updates that shape's executable in
// place (new kernel arguments: buffers, a light direction, a time's atoms), and one of a new
// shape is instantiated. An update across shapes is refused by CUDA (a topology change), so an
// executable is kept per shape rather than one that every new shape would throw away.
template <typename Shape>
class GraphExecutables {
 public:
  explicit GraphExecutables(const char* what) : what_(what) {}
  GraphExecutables(const GraphExecutables&) = delete;
  GraphExecutables& operator=(const GraphExecutables&) = delete;
  ~GraphExecutables() { clear(); }
  // The executable of `shape`, made to run `graph`.
  StatusOr<cudaGraphExec_t> executable(const Shape& shape, cudaGraph_t graph) {
    auto it = execs_.find(shape);
    if (it != execs_.end()) {
      cudaGraphExecUpdateResultInfo info{};
      if (cudaGraphExecUpdate(it->second, graph, &info) == cudaSuccess) {
        ++updated;
        return it->second;
      }
      // Same shape yet refused (not expected): say so, and instantiate afresh.
      cudaGetLastError();
      log_backend_warning(std::string(what_) + "'s graph update was refused (result " +
                          std::to_string(static_cast<int>(info.result)) + "); instantiating");
      cudaGraphExecDestroy(it->second);
      execs_.erase(it);
    }
    if (execs_.size() >= kMaxShapes) clear();
    cudaGraphExec_t exec = nullptr;
    HVC_CUDA_RETURN_IF_ERROR(cudaGraphInstantiate(&exec, graph, 0));
    execs_[shape] = exec;
    ++instantiated;
    return exec;
  }
  std::uint64_t instantiated = 0, updated = 0;

 private:
  static constexpr std::size_t kMaxShapes = 8;  // shapes a server runs; beyond, start over
  void clear() {
    for (auto& [s, exec] : execs_) cudaGraphExecDestroy(exec);
    execs_.clear();
  }
  const char* what_;
  std::map<Shape, cudaGraphExec_t> execs_;
};

// The light sweep as one CUDA graph: captured per call (the light direction and buffers are
// kernel arguments); its shape is the slice count and the launch grid.
struct SweepShape {
  int slices;
  unsigned grid_x, grid_y;
  int slices_per_launch;
  bool operator<(const SweepShape& o) const {
    return std::tie(slices, grid_x, grid_y, slices_per_launch) <
           std::tie(o.slices, o.grid_x, o.grid_y, o.slices_per_launch);
  }
};

class SweepGraph {
 public:
  // Records `launches` on `stream` (the node stream, under its lock: nothing else may enqueue
  // there during the capture) and makes the executable graph of `shape` current; launch() runs
  // it there.
  template <typename Launches>
  Status capture(cudaStream_t stream, SweepShape shape, Launches&& launches) {
    cudaGraph_t graph = nullptr;
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamBeginCapture(stream, cudaStreamCaptureModeThreadLocal));
    launches(stream);
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamEndCapture(stream, &graph));
    StatusOr<cudaGraphExec_t> exec = execs_.executable(shape, graph);
    cudaGraphDestroy(graph);
    HVC_RETURN_IF_ERROR(exec.status());
    current_ = *exec;
    return ok_status();
  }
  Status launch(cudaStream_t stream) {
    HVC_CUDA_RETURN_IF_ERROR(cudaGraphLaunch(current_, stream));
    return ok_status();
  }

 private:
  GraphExecutables<SweepShape> execs_{"the light sweep"};
  cudaGraphExec_t current_ = nullptr;
};

// A node batch's graph's shape: each node's type and, for a kernel, its function and launch
// dimensions, in the graph's order. Batches of one scene's chain at different times share it.
using BatchShape = std::vector<std::uintptr_t>;

StatusOr<BatchShape> batch_shape(cudaGraph_t graph) {
  std::size_t count = 0;
  HVC_CUDA_RETURN_IF_ERROR(cudaGraphGetNodes(graph, nullptr, &count));
  std::vector<cudaGraphNode_t> nodes(count);
  HVC_CUDA_RETURN_IF_ERROR(cudaGraphGetNodes(graph, nodes.data(), &count));
  BatchShape shape{count};
  for (cudaGraphNode_t n : nodes) {
    cudaGraphNodeType type{};
    HVC_CUDA_RETURN_IF_ERROR(cudaGraphNodeGetType(n, &type));
    shape.push_back(static_cast<std::uintptr_t>(type));
    if (type != cudaGraphNodeTypeKernel) continue;
    cudaKernelNodeParams k{};
    HVC_CUDA_RETURN_IF_ERROR(cudaGraphKernelNodeGetParams(n, &k));
    shape.insert(shape.end(),
                 {reinterpret_cast<std::uintptr_t>(k.func), k.gridDim.x, k.gridDim.y, k.gridDim.z,
                  k.blockDim.x, k.blockDim.y, k.blockDim.z, k.sharedMemBytes});
  }
  return shape;
}

// The graphs of the backend's node batches and how many were launched (guarded by the node
// stream's lock).
struct BatchGraphs {
  GraphExecutables<BatchShape> execs{"a node batch"};
  std::uint64_t launched = 0;
};

// A node batch on the CUDA backend (Backend::begin_node_batch): the node stream captures from
// begin to submit, with the node lock held, and submit launches the captured kernels as one
// graph after the setup stream's allocations and uploads; then the batch's frees and ready
// events follow the launch on the node stream.
class GraphNodeBatch final : public Backend::NodeBatch {
 public:
  static StatusOr<std::unique_ptr<Backend::NodeBatch>> begin(std::shared_ptr<NodeStream> node,
                                                             BatchGraphs& graphs) {
    std::unique_lock<std::recursive_mutex> lock(node->mutex);
    if (node->capturing()) {
      return failed_precondition("a node batch is already open on this thread");
    }
    HVC_CUDA_RETURN_IF_ERROR(cudaSetDevice(node->device));
    // Relaxed: allocations and copies on the setup stream are allowed while the node stream
    // captures (the thread-local mode refuses them).
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamBeginCapture(node->stream, cudaStreamCaptureModeRelaxed));
    return std::unique_ptr<Backend::NodeBatch>(
        new GraphNodeBatch(std::move(node), graphs, std::move(lock)));
  }
  ~GraphNodeBatch() override {
    if (open_) {
      (void)close(failed_precondition("its node batch was dropped before it was submitted"), false);
    }
  }
  Status submit() override {
    if (!open_) return failed_precondition("this node batch was already submitted");
    return close(ok_status(), true);
  }

 private:
  GraphNodeBatch(std::shared_ptr<NodeStream> node, BatchGraphs& graphs,
                 std::unique_lock<std::recursive_mutex> lock)
      : node_(std::move(node)), graphs_(graphs), lock_(std::move(lock)) {
    node_->capture = &capture_;
  }
  // Ends the capture and launches the graph where `launch` and nothing failed; the batch's
  // volumes are then ready or fail with what went wrong. The frees follow either way.
  Status close(Status why_not, bool launch) {
    open_ = false;
    node_->capture = nullptr;
    cudaGraph_t graph = nullptr;
    const cudaError_t ended = cudaStreamEndCapture(node_->stream, &graph);
    if (ended != cudaSuccess) cudaGetLastError();
    const Status captured = why_not.ok() && ended != cudaSuccess
                                ? internal_error(std::string("a node batch's capture failed: ") +
                                                 cudaGetErrorString(ended))
                                : why_not;
    const Status waited = node_->wait_for_setup();
    const Status s = !captured.ok() ? captured
                     : !waited.ok() ? waited
                     : launch       ? run(graph)
                                    : ok_status();
    if (graph != nullptr) cudaGraphDestroy(graph);
    for (CudaVolume* v : capture_.made) {
      if (s.ok()) {
        const Status recorded = v->record_ready();
        if (!recorded.ok()) v->fail(recorded);
      } else {
        v->fail(s);
      }
    }
    for (void* p : capture_.frees) cudaFreeAsync(p, node_->stream);
    capture_ = {};
    lock_.unlock();
    return s;
  }
  Status run(cudaGraph_t graph) {
    HVC_ASSIGN_OR_RETURN(const BatchShape shape, batch_shape(graph));
    if (shape.front() == 0) return ok_status();  // nothing queued (host volumes only)
    HVC_ASSIGN_OR_RETURN(const cudaGraphExec_t exec, graphs_.execs.executable(shape, graph));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(node_->begin, node_->stream));
    HVC_CUDA_RETURN_IF_ERROR(cudaGraphLaunch(exec, node_->stream));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(node_->end, node_->stream));
    node_->timed = true;
    ++graphs_.launched;
    return ok_status();
  }

  std::shared_ptr<NodeStream> node_;
  BatchGraphs& graphs_;  // guarded by the node lock
  std::unique_lock<std::recursive_mutex> lock_;
  NodeCapture capture_;
  bool open_ = true;
};

// A buffer that grows and is reused across calls: device memory (frame outputs), or page-locked
// host memory (staging: device-to-host copies into it run at the bus's speed and asynchronously
// on a stream, where pageable memory is staged by the driver).
enum class Memory { kDevice, kPinnedHost };

template <typename T, Memory kind = Memory::kDevice>
struct ReusableBuffer {
  T* ptr = nullptr;
  std::size_t capacity = 0;
  ~ReusableBuffer() { release(); }
  Status reserve(std::size_t count) {
    if (count <= capacity) return ok_status();
    release();
    void* p = nullptr;
    HVC_CUDA_RETURN_IF_ERROR(kind == Memory::kDevice ? cudaMalloc(&p, count * sizeof(T))
                                                     : cudaMallocHost(&p, count * sizeof(T)));
    ptr = static_cast<T*>(p);
    capacity = count;
    return ok_status();
  }

 private:
  void release() {
    if (ptr != nullptr) kind == Memory::kDevice ? cudaFree(ptr) : cudaFreeHost(ptr);
    ptr = nullptr;
    capacity = 0;
  }
};

// What one render in flight owns: its stream, its device outputs, its pinned staging and its
// timing events. Renders from different threads take different slots, so their kernels and
// copies overlap on the device instead of queueing behind one lock.
struct RenderSlot {
  cudaStream_t stream = nullptr;
  cudaEvent_t begin = nullptr, end = nullptr;
  ReusableBuffer<AtomPaint> atoms;
  ReusableBuffer<unsigned char> rgb8, yuv420;
  ReusableBuffer<float> rgb;
  ReusableBuffer<unsigned long long> samples;
  ReusableBuffer<unsigned char, Memory::kPinnedHost> staging;
  std::unique_ptr<NvjpegEncoder> jpeg;  // made on first use where nvJPEG is loaded
  ~RenderSlot() {
    jpeg.reset();  // before its stream
    if (begin) cudaEventDestroy(begin);
    if (end) cudaEventDestroy(end);
    if (stream) cudaStreamDestroy(stream);
  }
  // Interactive slots' streams at the device's highest priority, batch ones at its lowest: the
  // block scheduler then starts an interactive frame's blocks ahead of a long batch kernel's.
  Status create(WorkPriority priority) {
    int least = 0, greatest = 0;
    HVC_CUDA_RETURN_IF_ERROR(cudaDeviceGetStreamPriorityRange(&least, &greatest));
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamCreateWithPriority(
        &stream, cudaStreamNonBlocking, priority == WorkPriority::kInteractive ? greatest : least));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreate(&begin));
    HVC_CUDA_RETURN_IF_ERROR(cudaEventCreate(&end));
    return ok_status();
  }
};

class CudaBackend final : public Backend {
 public:
  CudaBackend(cudaDeviceProp prop, BackendOptions options, std::shared_ptr<NvjpegLibrary> nvjpeg,
              std::shared_ptr<NodeStream> node)
      : prop_(prop),
        options_(options),
        nvjpeg_(std::move(nvjpeg)),
        node_(std::move(node)),
        // Programmatic dependent launch needs sm_90; an earlier device launches as without it.
        sweep_overlap_(options.cuda_sweep_overlap && prop.major >= 9),
        volumes_(options.cuda_textures, options.cuda_half_texels, node_.get()) {}
  ~CudaBackend() override {
    NodeLock lock(*node_);
    for (auto& [key, f] : frames_) cudaFreeAsync(f.data, node_->stream);
  }
  BackendKind kind() const override { return BackendKind::kCuda; }
  std::string describe() const override {
    return std::string("cuda (") +
           (node_->device > 0 ? "device " + std::to_string(node_->device) + ", " : "") +
           prop_.name + ", sm_" + std::to_string(prop_.major) + std::to_string(prop_.minor) +
           (options_.cuda_textures ? ", hardware-filtered textures" : "") +
           (options_.cuda_textures && options_.cuda_half_texels ? " of 16-bit texels" : "") +
           (options_.cuda_render_min_blocks > 0
                ? ", registers for " + std::to_string(options_.cuda_render_min_blocks) +
                      " render blocks an SM"
                : "") +
           (nvjpeg_ ? ", JPEG by nvJPEG" : "") + ")";
  }
  std::string jpeg_encoder() const override { return nvjpeg_ ? "nvjpeg" : ""; }

  Status sample_points(const std::vector<float>& volume, GridDims dims,
                       const std::vector<Vec3f>& points, std::vector<float>& out) override {
    if (volume.size() != dims.count()) return invalid_argument("volume size does not match dims");
    out.resize(points.size());
    if (points.empty()) return ok_status();
    NodeLock lock(*node_);
    HVC_RETURN_IF_ERROR(outside_batch("sample_points"));
    cudaStream_t st = node_->stream;
    StreamBuffer<float> d_volume(*node_), d_out(*node_);
    StreamBuffer<Vec3f> d_points(*node_);
    HVC_RETURN_IF_ERROR(d_volume.upload(volume.data(), volume.size()));
    HVC_RETURN_IF_ERROR(d_points.upload(points.data(), points.size()));
    HVC_RETURN_IF_ERROR(d_out.allocate(points.size()));
    const int count = static_cast<int>(points.size());
    const int block = 256;
    cuda::sample_points_kernel<<<(count + block - 1) / block, block, 0, st>>>(
        d_volume.ptr, dims, d_points.ptr, d_out.ptr, count);
    HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpyAsync(out.data(), d_out.ptr, points.size() * sizeof(float),
                                             cudaMemcpyDeviceToHost, st));
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(st));
    return ok_status();
  }

  Status summarise_bricks(const NodeVolume& volume, const BrickGrid& grid,
                          std::vector<ValueRange>& ranges) override {
    HVC_RETURN_IF_ERROR(check_brick_grid(volume, grid));
    ranges.resize(grid.bricks.count());
    NodeLock lock(*node_);
    HVC_RETURN_IF_ERROR(outside_batch("summarise_bricks"));
    cudaStream_t st = node_->stream;
    StreamBuffer<float> uploaded(*node_);
    StreamBuffer<ValueRange> d_ranges(*node_);
    HVC_ASSIGN_OR_RETURN(const float* values, device_input(volume, uploaded));
    HVC_RETURN_IF_ERROR(d_ranges.allocate(ranges.size()));
    HVC_RETURN_IF_ERROR(
        for_each_voxel(st, grid.bricks, BrickRangeBody{values, grid}, d_ranges.ptr));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpyAsync(ranges.data(), d_ranges.ptr,
                                             ranges.size() * sizeof(ValueRange),
                                             cudaMemcpyDeviceToHost, st));
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(st));
    return ok_status();
  }

  StatusOr<VolumePtr> make_signed_distance(const NodeVolume& input,
                                           const DistanceTransformSettings& settings) override {
    HVC_RETURN_IF_ERROR(check_volume(input, "distance transform input"));
    const VolumeLayout& layout = input.layout;
    const GridDims d = layout.dims;
    const std::size_t n = d.count();
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<float> uploaded(*node_), d2a(*node_), d2b(*node_);
    StreamBuffer<int> fa(*node_), fb(*node_);
    StreamBuffer<EnvelopeEntry> envelope_scratch(*node_);
    StreamBuffer<Vec3f> seeds(*node_);
    HVC_ASSIGN_OR_RETURN(const float* field, device_input(input, uploaded));
    HVC_RETURN_IF_ERROR(d2a.allocate(n));
    HVC_RETURN_IF_ERROR(d2b.allocate(n));
    HVC_RETURN_IF_ERROR(fa.allocate(n));
    HVC_RETURN_IF_ERROR(fb.allocate(n));
    HVC_RETURN_IF_ERROR(seeds.allocate(n));
    const int longest = std::max(d.nx, std::max(d.ny, d.nz));
    long long most_lines = 0;
    for (int a = 0; a < 3; ++a) most_lines = std::max(most_lines, edt_line_count(a, d));
    const auto scratch_entries = static_cast<std::size_t>(most_lines) * longest;
    HVC_RETURN_IF_ERROR(envelope_scratch.allocate(scratch_entries));
    const EnvelopeScratch scratch{envelope_scratch.ptr};
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(n));

    const dim3 block(8, 8, 4);
    const dim3 grid = voxel_blocks(d, block);
    float* d2[2] = {d2a.ptr, d2b.ptr};
    int* feat[2] = {fa.ptr, fb.ptr};
    // A line's seeds fit the default 48 KB of shared memory up to 6144 points.
    const std::size_t line_shared = static_cast<std::size_t>(d.nx) * (sizeof(float) + sizeof(int));
    const bool block_lines = options_.cuda_edt_block_lines && line_shared <= 48 * 1024;
    HVC_RETURN_IF_ERROR(timer_start());
    if (block_lines) {  // the seeds and the x pass in one: a -> b
      const int threads = std::min(256, (d.nx + 31) / 32 * 32);
      cuda::edt_seed_x_pass_kernel<<<static_cast<unsigned>(edt_line_count(0, d)), threads,
                                     line_shared, st>>>(field, d, layout.geometry, settings.seeds,
                                                        length(layout.geometry.axes.col(0)),
                                                        d2b.ptr, fb.ptr, seeds.ptr);
    } else {
      cuda::seed_kernel<<<grid, block, 0, st>>>(field, d, layout.geometry, settings.seeds, d2a.ptr,
                                                fa.ptr, seeds.ptr);
    }
    // The separable passes: x (a -> b, unless made with the seeds), y (b -> a), z (a -> b).
    const int line_parts = std::clamp(options_.cuda_edt_line_parts, 1, kEnvelopeMaxLineParts);
    for (int axis = block_lines ? 1 : 0; axis < 3; ++axis) {
      const int src = axis % 2, dst = 1 - src;
      const long long lines = edt_line_count(axis, d);
      const float spacing = length(layout.geometry.axes.col(axis));
      const auto blocks =
          static_cast<unsigned>((lines + cuda::kEdtPassLines - 1) / cuda::kEdtPassLines);
      auto pass = [&](auto kernel) {
        kernel<<<blocks, cuda::kEdtPassLines * line_parts, 0, st>>>(
            axis, d, spacing, d2[src], feat[src], d2[dst], feat[dst], scratch);
      };
      switch (line_parts) {
        case 1:
          pass(cuda::edt_pass_kernel<1>);
          break;
        case 2:
          pass(cuda::edt_pass_kernel<2>);
          break;
        case 3:
          pass(cuda::edt_pass_kernel<3>);
          break;
        default:
          pass(cuda::edt_pass_kernel<4>);
          break;
      }
    }
    int* current = fb.ptr;
    int* spare = fa.ptr;
    const dim3 correct_block(cuda::kCorrectBlockX, cuda::kCorrectBlockY, cuda::kCorrectBlockZ);
    const dim3 correct_grid = voxel_blocks(d, correct_block);
    const float* seed_d2 = d2b.ptr;  // the z pass's: each voxel's nearest seed voxel
    const float band2 = correction_band_squared(settings, layout);
    for (int pass = 0; pass + 1 < settings.correction_passes; ++pass) {
      cuda::correct_kernel<<<correct_grid, correct_block, 0, st>>>(
          current, spare, seeds.ptr, seed_d2, band2, corrects_far(settings, pass), d,
          layout.geometry);
      std::swap(current, spare);
    }
    if (settings.correction_passes > 0) {
      cuda::correct_final_kernel<<<correct_grid, correct_block, 0, st>>>(
          current, seeds.ptr, seed_d2, band2, field, settings.seeds, d, layout.geometry,
          grid_diagonal(layout), out->data());
    } else {
      cuda::finalize_kernel<<<grid, block, 0, st>>>(current, seeds.ptr, field, settings.seeds, d,
                                                    layout.geometry, grid_diagonal(layout),
                                                    out->data());
    }
    HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    HVC_RETURN_IF_ERROR(timer_stop());
    return finish(layout, std::move(out));
  }

  StatusOr<VolumePtr> make_transmittance(const NodeVolume& input, Vec3f light_direction) override {
    LightSweep sweep;
    int na = 0, nb = 0;
    HVC_RETURN_IF_ERROR(plan_light_transmittance(input, light_direction, sweep, na, nb));
    const GridDims d = input.layout.dims;
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<float> uploaded(*node_);
    HVC_ASSIGN_OR_RETURN(const float* sigma, device_input(input, uploaded));
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(d.count()));
    float* t = out->data();
    const int per_launch = std::clamp(options_.cuda_sweep_slices_per_launch, 0, 16);
    const SweepLaunchPlan plan = plan_sweep_launch(sweep, std::max(per_launch, 1));
    // light_tile_kernel makes one voxel of a tile's region (its halo included) per thread.
    if (plan.region_cells > 1024)
      return internal_error("light sweep: a tile's region exceeds a block");
    const auto tile_threads = static_cast<unsigned>((plan.region_cells + 31) / 32 * 32);
    const dim3 block(kSweepTile, kSweepTile);
    const dim3 grid((na + kSweepTile - 1) / kSweepTile, (nb + kSweepTile - 1) / kSweepTile);
    auto launches = [&](cudaStream_t stream) {
      const int steps = d[sweep.axis];
      if (per_launch > 0) {
        // Each launch after the first may start while the one before sweeps (a programmatic
        // dependent launch): its blocks load their extinction, then wait for that launch's
        // slices. The first waits in full for what made the extinction.
        cudaLaunchAttribute overlap{};
        overlap.id = cudaLaunchAttributeProgrammaticStreamSerialization;
        overlap.val.programmaticStreamSerializationAllowed = 1;
        for (int first = 0; first < steps; first += plan.slices) {
          cudaLaunchConfig_t config{};
          config.gridDim = grid;
          config.blockDim = dim3(tile_threads);
          config.dynamicSmemBytes = plan.shared_bytes;
          config.stream = stream;
          const bool overlapped = sweep_overlap_ && first > 0;
          config.attrs = overlapped ? &overlap : nullptr;
          config.numAttrs = overlapped ? 1 : 0;
          cudaLaunchKernelEx(&config, cuda::light_tile_kernel, sigma, t, d, sweep, first,
                             plan.slices, kSweepTile, na, nb);
        }
        return;
      }
      for (int s = 0, slice = sweep.first_slice; s < steps; ++s, slice += sweep.step) {
        cuda::light_slice_kernel<<<grid, block, 0, stream>>>(sigma, t, d, sweep, slice, na, nb);
      }
    };
    // In a batch the launches join the batch's graph.
    const bool own_graph = options_.cuda_graphs && !node_->capturing();
    if (own_graph) {
      // Captured outside the timed span: the kernels alone are timed, as for the slice loop.
      HVC_RETURN_IF_ERROR(sweep_graph_.capture(
          st, SweepShape{d[sweep.axis], grid.x, grid.y, per_launch > 0 ? plan.slices : 0},
          launches));
    }
    HVC_RETURN_IF_ERROR(timer_start());
    if (own_graph) {
      HVC_RETURN_IF_ERROR(sweep_graph_.launch(st));
    } else {
      launches(st);
    }
    HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    HVC_RETURN_IF_ERROR(timer_stop());
    return finish(input.layout, std::move(out));
  }

  StatusOr<VolumePtr> make_warp_blend(const WarpBlend& blend, const VolumeLayout& layout,
                                      const std::shared_ptr<const void>& frames_owner) override {
    if (!(layout.dims == blend.dims)) return invalid_argument("warp: layout and blend differ");
    const GridDims d = blend.dims;
    const std::size_t atoms = static_cast<std::size_t>(std::max(0, blend.atom_count));
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<double> lo_copy(*node_), hi_copy(*node_);
    StreamBuffer<Vec3d> d_interpolated(*node_), d_lo_atoms(*node_), d_hi_atoms(*node_);
    WarpBlend on_device = blend;
    HVC_ASSIGN_OR_RETURN(on_device.lo.values, frame_on_device(blend.lo, frames_owner, lo_copy));
    HVC_ASSIGN_OR_RETURN(on_device.hi.values, frame_on_device(blend.hi, frames_owner, hi_copy));
    on_device.interpolated = nullptr;
    on_device.lo.atoms = on_device.hi.atoms = nullptr;
    if (atoms > 0) {
      HVC_RETURN_IF_ERROR(d_interpolated.upload(blend.interpolated, atoms, node_->uploads));
      HVC_RETURN_IF_ERROR(d_lo_atoms.upload(blend.lo.atoms, atoms, node_->uploads));
      HVC_RETURN_IF_ERROR(d_hi_atoms.upload(blend.hi.atoms, atoms, node_->uploads));
      on_device.interpolated = d_interpolated.ptr;
      on_device.lo.atoms = d_lo_atoms.ptr;
      on_device.hi.atoms = d_hi_atoms.ptr;
    }
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(d.count()));
    const dim3 block(8, 8, 4);
    HVC_RETURN_IF_ERROR(timer_start());
    cuda::warp_blend_kernel<<<voxel_blocks(d, block), block, 0, st>>>(on_device, out->data());
    HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    HVC_RETURN_IF_ERROR(timer_stop());
    return finish(layout, std::move(out));
  }

  StatusOr<VolumePtr> make_primitives(const VolumeLayout& layout,
                                      const std::vector<SdfPrimitive>& primitives,
                                      float empty) override {
    const GridDims d = layout.dims;
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<SdfPrimitive> d_prims(*node_);
    HVC_RETURN_IF_ERROR(d_prims.upload(primitives.data(), primitives.size(), node_->uploads));
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(d.count()));
    HVC_RETURN_IF_ERROR(for_each_voxel(
        st, d,
        PrimitivesVoxel{layout.geometry, d_prims.ptr, static_cast<int>(primitives.size()), empty},
        out->data()));
    return finish(layout, std::move(out));
  }

  StatusOr<VolumePtr> make_combination(SdfCombine op, float smoothness, const NodeVolume& a,
                                       const NodeVolume& b) override {
    HVC_RETURN_IF_ERROR(check_combine_sdf(a, b));
    const long long n = static_cast<long long>(a.size());
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<float> a_copy(*node_), b_copy(*node_);
    HVC_ASSIGN_OR_RETURN(const float* d_a, device_input(a, a_copy));
    HVC_ASSIGN_OR_RETURN(const float* d_b, device_input(b, b_copy));
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(a.size()));
    HVC_RETURN_IF_ERROR(for_each_voxel(
        st, a.layout.dims, CombineVoxel{op, smoothness, d_a, d_b, a.layout.dims}, out->data()));
    return finish(a.layout, std::move(out));
  }

  StatusOr<VolumePtr> make_extinction(const NodeVolume& shape, const VolumeLayout& lit, Vec3f ratio,
                                      const TransferFunctionParams& tf) override {
    HVC_RETURN_IF_ERROR(check_extinction_volume(shape, lit, ratio));
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<float> shape_copy(*node_);
    HVC_ASSIGN_OR_RETURN(const float* d_shape, device_input(shape, shape_copy));
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(lit.dims.count()));
    HVC_RETURN_IF_ERROR(for_each_voxel(
        st, lit.dims, ExtinctionVoxel{d_shape, shape.layout.dims, ratio, tf}, out->data()));
    return finish(lit, std::move(out));
  }

  StatusOr<std::array<VolumePtr, 3>> make_gradient(const NodeVolume& sdf) override {
    HVC_RETURN_IF_ERROR(check_volume(sdf, "stored gradient input"));
    const GridDims d = sdf.layout.dims;
    NodeLock lock(*node_);
    cudaStream_t st = node_->stream;
    StreamBuffer<float> sdf_copy(*node_);
    HVC_ASSIGN_OR_RETURN(const float* d_sdf, device_input(sdf, sdf_copy));
    std::array<std::unique_ptr<CudaVolume>, 3> made;
    for (auto& v : made) {
      HVC_ASSIGN_OR_RETURN(v, new_volume(d.count()));
    }
    HVC_RETURN_IF_ERROR(timer_start());
    HVC_RETURN_IF_ERROR(for_each_voxel(st, d, GradientVoxel{d_sdf, d, sdf.layout.geometry},
                                       made[0]->data(), made[1]->data(), made[2]->data()));
    HVC_RETURN_IF_ERROR(timer_stop());
    std::array<VolumePtr, 3> g;
    for (std::size_t a = 0; a < 3; ++a) {
      HVC_ASSIGN_OR_RETURN(g[a], finish(sdf.layout, std::move(made[a])));
    }
    return g;
  }

  StatusOr<VolumePtr> make_resident(const VolumePtr& volume) override {
    if (!volume) return invalid_argument("make_resident: no volume");
    if (resident_on(*volume, node_.get()) != nullptr) return volume;
    HVC_RETURN_IF_ERROR(check_volume(*volume, "resident copy"));
    const std::vector<float>& values = volume->values();
    NodeLock lock(*node_);
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<CudaVolume> out, new_volume(values.size()));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpyAsync(out->data(), values.data(),
                                             values.size() * sizeof(float), cudaMemcpyHostToDevice,
                                             node_->copy_stream()));
    return finish(volume->layout, std::move(out));
  }

  Status render(const RenderFrame& frame, const OutputFormats& formats,
                RenderOutput& out) override {
    HVC_RETURN_IF_ERROR(check_output_formats(formats));
    HVC_RETURN_IF_ERROR(check_render_frame(frame));
    HVC_CUDA_RETURN_IF_ERROR(cudaSetDevice(node_->device));
    std::map<const NodeVolume*, DeviceVolume> device;
    {
      std::lock_guard<std::mutex> lock(volumes_mutex_);
      for (const auto* v : {&frame.geometry, &frame.colour, &frame.overlay, &frame.lighting,
                            &frame.gradient[0], &frame.gradient[1], &frame.gradient[2]}) {
        if (!*v) continue;
        HVC_ASSIGN_OR_RETURN(device[v->get()], volumes_.device_copy(*v));
      }
    }
    HVC_ASSIGN_OR_RETURN(std::unique_ptr<RenderSlot> slot, take_slot(frame.priority));
    const Status s = render_on(*slot, frame, device, formats, out);
    give_back_slot(frame.priority, std::move(slot));
    return s;
  }

  StatusOr<DeviceMemory> device_memory() const override {
    std::size_t free = 0, total = 0;
    HVC_CUDA_RETURN_IF_ERROR(cudaSetDevice(node_->device));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemGetInfo(&free, &total));
    return DeviceMemory{total - free, total};
  }

  StatusOr<std::unique_ptr<NodeBatch>> begin_node_batch() override {
    if (!options_.cuda_node_graph) return Backend::begin_node_batch();
    return GraphNodeBatch::begin(node_, batch_graphs_);
  }
  NodeGraphCounters node_graph_counters() const override {
    NodeLock lock(*node_);
    return {batch_graphs_.launched, batch_graphs_.execs.instantiated, batch_graphs_.execs.updated};
  }

  double last_kernel_ms() const override {
    NodeLock lock(*node_);
    float ms = 0;
    if (!node_->timed || cudaEventSynchronize(node_->end) != cudaSuccess ||
        cudaEventElapsedTime(&ms, node_->begin, node_->end) != cudaSuccess) {
      return -1.0;
    }
    return ms;
  }

 private:
  // Node operations' pieces; each runs with the node lock held.
  //
  // `v`'s values on the device: its own where resident here, else uploaded into `copy`.
  StatusOr<const float*> device_input(const NodeVolume& v, StreamBuffer<float>& copy) {
    if (const CudaVolume* resident = resident_on(v, node_.get())) return resident->data();
    const std::vector<float>& values = v.values();
    HVC_RETURN_IF_ERROR(copy.upload(values.data(), values.size()));
    return static_cast<const float*>(copy.ptr);
  }
  StatusOr<std::unique_ptr<CudaVolume>> new_volume(std::size_t count) {
    void* p = nullptr;
    HVC_RETURN_IF_ERROR(node_->allocate(&p, count * sizeof(float)));
    return std::make_unique<CudaVolume>(node_, static_cast<float*>(p));
  }
  // An operation that brings values back to the host cannot run while a batch captures.
  Status outside_batch(const char* what) const {
    if (!node_->capturing()) return ok_status();
    return failed_precondition(std::string(what) +
                               " waits for its result, which it cannot inside an open node "
                               "batch; submit the batch first");
  }
  StatusOr<VolumePtr> finish(const VolumeLayout& layout, std::unique_ptr<CudaVolume> out) {
    HVC_RETURN_IF_ERROR(out->mark_ready());
    return VolumePtr(std::make_shared<NodeVolume>(layout, std::move(out)));
  }
  // A series frame's values on the device: kept while `owner` lives (the series is immutable),
  // so each frame is uploaded once; without an owner, copied into `copy` for this call.
  StatusOr<const double*> frame_on_device(const WarpFrame& frame,
                                          const std::shared_ptr<const void>& owner,
                                          StreamBuffer<double>& copy) {
    const std::size_t count = frame.dims.count();
    if (!owner) {
      HVC_RETURN_IF_ERROR(copy.upload(frame.values, count));
      return static_cast<const double*>(copy.ptr);
    }
    for (auto it = frames_.begin(); it != frames_.end();) {
      if (it->second.owner.expired()) {
        node_->release(it->second.data);
        it = frames_.erase(it);
      } else {
        ++it;
      }
    }
    auto it = frames_.find(frame.values);
    if (it != frames_.end() && it->second.count == count)
      return static_cast<const double*>(it->second.data);
    void* p = nullptr;
    HVC_RETURN_IF_ERROR(node_->allocate(&p, count * sizeof(double)));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpyAsync(p, frame.values, count * sizeof(double),
                                             cudaMemcpyHostToDevice, node_->copy_stream()));
    if (it != frames_.end()) node_->release(it->second.data);
    frames_[frame.values] = {owner, static_cast<double*>(p), count};
    return static_cast<const double*>(p);
  }
  // The span of one operation's kernels; in a batch the graph's launch is timed instead.
  Status timer_start() {
    if (node_->capturing()) return ok_status();
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(node_->begin, node_->stream));
    return ok_status();
  }
  Status timer_stop() {
    if (node_->capturing()) return ok_status();
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(node_->end, node_->stream));
    node_->timed = true;
    return ok_status();
  }

  StatusOr<std::unique_ptr<RenderSlot>> take_slot(WorkPriority priority) {
    {
      std::lock_guard<std::mutex> lock(slots_mutex_);
      auto& free = free_slots_[static_cast<int>(priority)];
      if (!free.empty()) {
        auto slot = std::move(free.back());
        free.pop_back();
        return StatusOr<std::unique_ptr<RenderSlot>>(std::move(slot));
      }
    }
    auto slot = std::make_unique<RenderSlot>();
    HVC_RETURN_IF_ERROR(slot->create(priority));
    return StatusOr<std::unique_ptr<RenderSlot>>(std::move(slot));
  }
  void give_back_slot(WorkPriority priority, std::unique_ptr<RenderSlot> slot) {
    std::lock_guard<std::mutex> lock(slots_mutex_);
    free_slots_[static_cast<int>(priority)].push_back(std::move(slot));
  }

  // The ray cast, the optional YUV conversion and the copies back, all on the slot's stream.
  Status render_on(RenderSlot& slot, const RenderFrame& frame,
                   const std::map<const NodeVolume*, DeviceVolume>& device,
                   const OutputFormats& formats, RenderOutput& out) {
    cudaStream_t st = slot.stream;
    HVC_RETURN_IF_ERROR(slot.atoms.reserve(std::max<std::size_t>(frame.atoms.size(), 1)));
    if (!frame.atoms.empty()) {
      HVC_CUDA_RETURN_IF_ERROR(cudaMemcpyAsync(slot.atoms.ptr, frame.atoms.data(),
                                               frame.atoms.size() * sizeof(AtomPaint),
                                               cudaMemcpyHostToDevice, st));
    }
    const RenderParams rp = with_render_terms(frame.params);
    const int w = rp.camera.width, h = rp.camera.height;
    const std::size_t channels = static_cast<std::size_t>(w) * h * 3;
    const Yuv420Layout yuv = yuv420_layout(w, h);
    HVC_RETURN_IF_ERROR(slot.rgb8.reserve(channels));
    if (formats.rgb_float) HVC_RETURN_IF_ERROR(slot.rgb.reserve(channels));
    const bool gpu_jpeg = formats.jpeg_quality > 0 && nvjpeg_ != nullptr;
    // Planes are made for a JPEG too: nvJPEG encodes them here, or the caller does.
    const bool planes = formats.yuv420 || formats.jpeg_quality > 0;
    if (planes) HVC_RETURN_IF_ERROR(slot.yuv420.reserve(yuv.total_bytes()));
    HVC_RETURN_IF_ERROR(slot.samples.reserve(1));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemsetAsync(slot.samples.ptr, 0, sizeof(unsigned long long), st));

    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(slot.begin, st));
    const dim3 block(16, 8);
    static_assert(16 * 8 == cuda::kRenderBlockThreads);
    const dim3 grid((w + block.x - 1) / block.x, (h + block.y - 1) / block.y);
    auto launch = [&](auto volumes) {
      using V = decltype(volumes);
      auto run = [&](auto kernel) {
        kernel<<<grid, block, 0, st>>>(rp, volumes, slot.rgb8.ptr,
                                       formats.rgb_float ? slot.rgb.ptr : nullptr,
                                       slot.samples.ptr);
      };
      switch (options_.cuda_render_min_blocks) {  // one of kCudaRenderMinBlocksChoices
        case 4:
          return run(cuda::render_kernel_bounded<V, 4>);
        case 6:
          return run(cuda::render_kernel_bounded<V, 6>);
        case 8:
          return run(cuda::render_kernel_bounded<V, 8>);
        default:
          return run(cuda::render_kernel<V>);
      }
    };
    auto data_of = [&](const NodeVolume& v) { return device.at(&v).data; };
    auto texture_of = [&](const NodeVolume& v) { return device.at(&v).texture; };
    if (options_.cuda_textures) {
      launch(make_render_volumes<cuda::TextureRenderVolumes>(frame, data_of, texture_of,
                                                             slot.atoms.ptr));
    } else {
      launch(make_render_volumes(frame, data_of, texture_of, slot.atoms.ptr));
    }
    HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    HVC_CUDA_RETURN_IF_ERROR(cudaEventRecord(slot.end, st));
    if (planes) {
      const dim3 yblock(32, 8);
      const dim3 ygrid((yuv.chroma_width + 31) / 32, (yuv.chroma_height + 7) / 8);
      cuda::yuv420_kernel<<<ygrid, yblock, 0, st>>>(slot.rgb8.ptr, yuv, slot.yuv420.ptr);
      HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    }
    out.jpeg.clear();
    out.jpeg_ms = 0.0;
    if (gpu_jpeg) {
      // The render's work first, so the time below is the encoder's alone.
      HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(st));
      const auto jpeg_start = std::chrono::steady_clock::now();
      const Status encoded = encode_on_device(slot, yuv, formats.jpeg_quality, out.jpeg);
      out.jpeg_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - jpeg_start)
              .count();
      if (!encoded.ok()) {
        log_backend_warning("nvJPEG failed on a frame (" + encoded.to_string() +
                            "); its planes go to the CPU encoder");
      }
    }
    // The planes leave the device where asked for, or where no JPEG was made of them.
    const bool planes_back = formats.yuv420 || (formats.jpeg_quality > 0 && out.jpeg.empty());

    // One staging area: samples, then each output asked for.
    struct Part {
      const void* device;
      std::size_t bytes;
    };
    std::vector<Part> parts{{slot.samples.ptr, sizeof(unsigned long long)}};
    if (formats.rgb8) parts.push_back({slot.rgb8.ptr, channels});
    if (formats.rgb_float) parts.push_back({slot.rgb.ptr, channels * sizeof(float)});
    if (planes_back) parts.push_back({slot.yuv420.ptr, yuv.total_bytes()});
    // Each part starts 16-byte aligned in the staging buffer.
    std::vector<std::size_t> offsets;
    std::size_t total = 0;
    for (const Part& p : parts) {
      offsets.push_back(total);
      total += (p.bytes + 15) / 16 * 16;
    }
    HVC_RETURN_IF_ERROR(slot.staging.reserve(total));
    std::vector<const unsigned char*> staged;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      HVC_CUDA_RETURN_IF_ERROR(cudaMemcpyAsync(slot.staging.ptr + offsets[i], parts[i].device,
                                               parts[i].bytes, cudaMemcpyDeviceToHost, st));
      staged.push_back(slot.staging.ptr + offsets[i]);
    }
    const auto wait_start = std::chrono::steady_clock::now();
    HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(st));
    const auto unstage_start = std::chrono::steady_clock::now();
    float kernel_ms = 0;
    HVC_CUDA_RETURN_IF_ERROR(cudaEventElapsedTime(&kernel_ms, slot.begin, slot.end));

    out.width = w;
    out.height = h;
    out.kernel_ms = kernel_ms;
    unsigned long long samples = 0;
    std::memcpy(&samples, staged[0], sizeof samples);
    out.samples = samples;
    std::size_t next = 1;
    auto unstage = [&](bool wanted, auto& vec, std::size_t count) {
      if (!wanted) {
        vec.clear();
        return;
      }
      vec.resize(count);
      std::memcpy(vec.data(), staged[next++], count * sizeof(vec[0]));
    };
    unstage(formats.rgb8, out.rgb8, channels);
    unstage(formats.rgb_float, out.rgb, channels);
    unstage(planes_back, out.yuv420, yuv.total_bytes());
    const auto unstaged = std::chrono::steady_clock::now();
    out.wait_ms = std::chrono::duration<double, std::milli>(unstage_start - wait_start).count();
    out.unstage_ms = std::chrono::duration<double, std::milli>(unstaged - unstage_start).count();
    return ok_status();
  }

  // Encodes the slot's planes with nvJPEG on its stream and copies the bitstream into
  // out.jpeg; on failure out.jpeg is left empty.
  Status encode_on_device(RenderSlot& slot, const Yuv420Layout& yuv, int quality,
                          std::vector<std::uint8_t>& jpeg) {
    jpeg.clear();
    if (!slot.jpeg) {
      HVC_ASSIGN_OR_RETURN(slot.jpeg, nvjpeg_->make_encoder(slot.stream));
    }
    HVC_RETURN_IF_ERROR(slot.jpeg->encode_yuv420(slot.yuv420.ptr, yuv, quality));
    const Status s = slot.jpeg->retrieve(jpeg);
    if (!s.ok()) jpeg.clear();
    return s;
  }

  cudaDeviceProp prop_;
  BackendOptions options_;
  std::shared_ptr<NvjpegLibrary> nvjpeg_;  // null: JPEG on the CPU
  std::shared_ptr<NodeStream> node_;
  bool sweep_overlap_;        // options_.cuda_sweep_overlap where the device has it
  SweepGraph sweep_graph_;    // guarded by node_->mutex
  BatchGraphs batch_graphs_;  // guarded by node_->mutex
  // Series frames on the device, by their host values; guarded by node_->mutex.
  struct DeviceFrame {
    std::weak_ptr<const void> owner;
    double* data;
    std::size_t count;
  };
  std::map<const double*, DeviceFrame> frames_;
  std::mutex volumes_mutex_;
  DeviceVolumeCache volumes_;  // guarded by volumes_mutex_
  std::mutex slots_mutex_;
  // Per priority (WorkPriority's values); guarded by slots_mutex_.
  std::vector<std::unique_ptr<RenderSlot>> free_slots_[2];
};

}  // namespace

int cuda_device_count() {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" error
    return 0;
  }
  return count;
}

StatusOr<std::unique_ptr<Backend>> make_cuda_backend(const BackendOptions& options) {
  const auto& choices = kCudaRenderMinBlocksChoices;
  if (std::find(std::begin(choices), std::end(choices), options.cuda_render_min_blocks) ==
      std::end(choices)) {
    return invalid_argument("cuda_render_min_blocks must be 0, 4, 6 or 8, not " +
                            std::to_string(options.cuda_render_min_blocks));
  }
  const int count = cuda_device_count();
  if (count == 0) {
    return failed_precondition("the CUDA backend was asked for, but no CUDA device is present");
  }
  const int device = options.cuda_device;
  if (device < 0 || device >= count) {
    return invalid_argument("CUDA device " + std::to_string(device) +
                            " does not exist (this host has " + std::to_string(count) + ")");
  }
  cudaDeviceProp prop{};
  HVC_CUDA_RETURN_IF_ERROR(cudaGetDeviceProperties(&prop, device));
  HVC_CUDA_RETURN_IF_ERROR(cudaSetDevice(device));
  std::shared_ptr<NvjpegLibrary> nvjpeg;
  if (options.cuda_jpeg) {
    auto loaded = NvjpegLibrary::load();
    if (loaded.ok()) {
      nvjpeg = *std::move(loaded);
      log_backend_info("JPEG on the GPU with nvJPEG (" + nvjpeg->file() + ")");
    } else {
      log_backend_info("JPEG on the CPU with libjpeg-turbo: " + loaded.status().message());
    }
  }
  // Node operations allocate in stream order from the device's pool; keep what they free
  // (up to 4 GiB) for the next time change rather than giving it back to the driver.
  cudaMemPool_t pool = nullptr;
  HVC_CUDA_RETURN_IF_ERROR(cudaDeviceGetDefaultMemPool(&pool, device));
  std::uint64_t keep = std::uint64_t(4) << 30;
  HVC_CUDA_RETURN_IF_ERROR(cudaMemPoolSetAttribute(pool, cudaMemPoolAttrReleaseThreshold, &keep));
  auto node = std::make_shared<NodeStream>();
  node->device = device;
  HVC_RETURN_IF_ERROR(node->create());
  return std::unique_ptr<Backend>(
      std::make_unique<CudaBackend>(prop, options, std::move(nvjpeg), std::move(node)));
}

}  // namespace hvc

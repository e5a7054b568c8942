// Layer state: per instance, per device, and what the device tracks. Every intercept looks its object up
// by dispatch key (the loader's dispatch pointer, shared by a device, its queues and command buffers).
#pragma once

#include <vulkan/vulkan.h>
#include <vulkan/vk_layer.h>
#include <vulkan/utility/vk_dispatch_table.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "lower/dispatch_info.h"
#include "runtime/memory.h"

namespace serlayer::rt {

enum class Mode { Auto, Force, Off };
// The layer's options, per instance (settings.cpp): the mode, whether the fast path is taken (off: every trace
// is lowered the general way, DESIGN.md "Fast path"), and the hit records the selector covers for a
// vkCmdTraceRaysIndirect2KHR trace, whose hit region only the device knows (DESIGN.md "Selector TLAS").
inline constexpr uint32_t kDefaultIndirectHitRecords = 4096;
struct LayerSettings {
  Mode mode = Mode::Auto;
  bool fastPath = true;
  uint32_t indirectHitRecords = kDefaultIndirectHitRecords;
};
LayerSettings readSettings(const VkInstanceCreateInfo* ci, const VkAllocationCallbacks* alloc);
// VK_SER_EMULATION_VALIDATE=1: spirv-val on every lowered module at pipeline creation (LoweringOptions::validate).
bool validateEnabled();

inline constexpr const char* kLayerName = "VK_LAYER_SER_emulation";
inline constexpr uint32_t kSlotWords = 78;       // DESIGN.md, the largest side buffer slot
// The most invocations one trace of a lowered pipeline can have: each needs a slot (of at most kSlotWords
// words), and the side buffer stays below 4 GiB (DESIGN.md, "What the shaders read").
inline constexpr uint32_t kSlotBytes = 4 * kSlotWords;
inline constexpr uint32_t kMaxSlots = UINT32_MAX / kSlotBytes;
namespace di = serlayer::dispatch_info;  // the DispatchInfo words the lowered shaders read
// The stages of a ray tracing pipeline.
inline constexpr VkShaderStageFlags kRtStages = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR |
                                                VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR |
                                                VK_SHADER_STAGE_INTERSECTION_BIT_KHR | VK_SHADER_STAGE_CALLABLE_BIT_KHR;
// An address as the shaders read it: two words, low then high (DESIGN.md).
inline void putAddress(uint32_t* w, VkDeviceAddress a) {
  w[0] = static_cast<uint32_t>(a);
  w[1] = static_cast<uint32_t>(a >> 32);
}
inline constexpr uint32_t kInstanceBytes = 4 * di::kInstanceWords;  // sizeof(VkAccelerationStructureInstanceKHR)
inline constexpr uint32_t kMinSelectorRecords = 64;

inline void* dispatchKey(const void* handle) { return *static_cast<void* const*>(handle); }

struct InstanceData {
  VkInstance instance = VK_NULL_HANDLE;
  VkuInstanceDispatchTable vt{};
  uint32_t apiVersion = VK_API_VERSION_1_0;
  LayerSettings settings;
  bool debugUtils = false;  // the application enabled VK_EXT_debug_utils: refusals also go to its messengers
  std::mutex mu;
  std::unordered_map<VkPhysicalDevice, bool> emulates;  // cached per physical device
};

// The emulation decision for a physical device (mode, its extensions).
bool physicalDeviceEmulates(InstanceData& inst, VkPhysicalDevice pd);
// The largest launch the emulation's side buffer can serve on the device (physical_device.cpp).
uint32_t emulatedLaunchLimit(VkPhysicalDevice pd, void (*down)(VkPhysicalDevice, VkPhysicalDeviceProperties2*));

struct SetLayoutInfo {
  struct Binding { VkDescriptorType type; uint32_t count; };
  std::map<uint32_t, Binding> bindings;  // ordered: writes roll over to the next binding (spec 14.2.4)
  bool pushDescriptor = false;
  bool descriptorBuffer = false;  // VK_DESCRIPTOR_SET_LAYOUT_CREATE_DESCRIPTOR_BUFFER_BIT_EXT
};
using SetLayoutPtr = std::shared_ptr<const SetLayoutInfo>;

// Acceleration-structure contents of one descriptor set (only AS bindings are kept).
struct SetContents {
  SetLayoutPtr layout;
  std::map<uint32_t, std::vector<VkAccelerationStructureKHR>> as;
  void resize(uint32_t variableCount, bool hasVariable);
  // Writes count handles from (binding, element), rolling over to the following bindings.
  void write(uint32_t binding, uint32_t element, uint32_t count, const VkAccelerationStructureKHR* handles);
  VkAccelerationStructureKHR get(uint32_t binding, uint32_t element) const;
};

// A pipeline layout the layer made, destroyed with the last holder.
struct OwnedLayout {
  struct DeviceData* dev = nullptr;
  VkPipelineLayout handle = VK_NULL_HANDLE;
  OwnedLayout() = default;
  OwnedLayout(const OwnedLayout&) = delete;
  OwnedLayout& operator=(const OwnedLayout&) = delete;
  ~OwnedLayout();
};

// An application's pipeline layout, which the driver gets unchanged. Its twin (DESIGN.md "What the shaders read")
// has the same set layouts and push constant ranges and one set more, the layer's (dispatchSet = the application's
// set count: one uniform buffer holding the DispatchInfo address): "compatible for set N" for every set N the
// application has (spec "Pipeline Layout Compatibility"), so what the application binds and pushes with its
// layout stays valid for a lowered pipeline, which alone is created with the twin. Made with the layout (its set
// layouts may be destroyed after it).
struct LayoutInfo {
  std::vector<SetLayoutPtr> setLayouts;
  std::shared_ptr<OwnedLayout> twin;  // null: noTwin says why
  uint32_t dispatchSet = 0;
  std::string noTwin;
};

struct PipelineInfo {
  VkPipelineLayout layout = VK_NULL_HANDLE;
  // The twin it was created with: alive even when the application destroys its layout after creating the
  // pipeline (the layer binds its set with it at each trace).
  std::shared_ptr<OwnedLayout> twin;
  uint32_t dispatchSet = 0;
  struct AsBinding { uint32_t set, binding, count, firstEntry; };
  std::vector<AsBinding> asBindings;
  uint32_t descriptorEntries = 0;
  bool needsTlasList = false;
  bool needsSelector = false;
  uint32_t slotWords = kSlotWords;  // PipelineLowering::slotWords
  // maxPipelineRayRecursionDepth as the application gave it and as the driver got it (DESIGN.md, "Recursion
  // depth"); with a dynamic stack size, the stack the raised depth adds to the application's (trace_rays.cpp).
  uint32_t appDepth = 0, depth = 0;
  bool dynamicStack = false;
  VkDeviceSize extraStack = 0;
};

struct BufferInfo {
  VkDeviceSize size = 0;
  VkBufferUsageFlags2 usage = 0;
  VkDeviceAddress address = 0;  // 0 until bound and queried
};

// What the layer's instance copy of a TLAS holds after a build or copy: the buffer and its instance count (0:
// nothing the shaders may read).
struct TlasCopy {
  std::shared_ptr<LayerBuffer> buffer;
  uint32_t count = 0;
  // Non-empty: the layer could take no copy of this build (why). Only a lowered trace that may read the TLAS
  // fails for it (vkEndCommandBuffer or vkQueueSubmit, submit.cpp); nothing else changes.
  std::string refused;
};
// Per TLAS, as recorded builds leave it (a recording's own, or the submission order's).
using TlasCopies = std::map<VkAccelerationStructureKHR, TlasCopy>;

struct AccelInfo {
  VkAccelerationStructureTypeKHR type{};
  VkDeviceAddress address = 0;
  std::shared_ptr<LayerBuffer> instances;  // the buffer the next recorded build copies into (reused while large enough)
  // The copy in submission order: host builds set it at once, a submitted command buffer sets what its recording
  // built (submit.cpp). A trace reads its own recording's copy of a TLAS built before it there, else this one.
  TlasCopy submitted;
  std::vector<std::shared_ptr<LayerBuffer>> retired;  // outgrown copies a pending command may still read
};

struct TemplateInfo {
  struct Entry { uint32_t binding, element, count; size_t offset, stride; };
  std::vector<Entry> asEntries;
  VkDescriptorUpdateTemplateType type{};
  VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
  uint32_t set = 0;
  VkPipelineBindPoint bindPoint{};
};

// One vkCmdTraceRays*KHR of a lowered pipeline, completed at submit.
struct DispatchRecord {
  uint32_t* info = nullptr;     // mapped DispatchInfo words
  uint32_t slots = 0;           // invocations; kIndirect: an indirect trace (the device's launch limit)
  uint32_t slotWords = 0;
  static constexpr uint32_t kIndirect = UINT32_MAX;
  uint32_t* entries = nullptr;  // mapped AS entry table; a submit that needs more entries moves it
  uint32_t capacityEntries = 0;
  uint32_t hitRecords = 0;
  // vkCmdTraceRaysIndirect2KHR: the SBT regions are copied on the device, and an execute beyond the selector
  // leaves di::kBeyondSelector for the host to report (reportBeyondSelector).
  bool indirect2 = false;
  bool needsSelector = false;
  bool needsTlasList = false;
  uint32_t descriptorEntries = 0;
  std::vector<PipelineInfo::AsBinding> asBindings;
  std::vector<VkDescriptorSet> sets;                        // bound at the trace, by set index
  std::map<uint32_t, std::shared_ptr<SetContents>> pushed;  // push descriptors, snapshot at the trace
  TlasCopies tlas;  // the TLASes its command buffer built before it (and their copies), snapshot at the trace
};

struct CmdState {
  VkCommandPool pool = VK_NULL_HANDLE;
  bool failed = false;
  std::string failMessage;
  VkPipeline rtPipeline = VK_NULL_HANDLE;
  std::vector<VkDescriptorSet> rtSets;
  std::map<uint32_t, std::shared_ptr<SetContents>> rtPushed;
  std::vector<DispatchRecord> dispatches;
  // vkCmdExecuteCommands: their dispatches complete with ours, seeing the TLASes this one built before.
  struct Secondary { VkCommandBuffer cb; TlasCopies tlas; };
  std::vector<Secondary> secondaries;
  TlasCopies tlas;  // the TLASes this recording built so far (its executed secondaries' included)
  bool simultaneousUse = false;  // begun with VK_COMMAND_BUFFER_USAGE_SIMULTANEOUS_USE_BIT
  uint32_t layerCommands = 0;    // commands of the layer's own recorded into this one (a test hook reads it)
  // vkCmdSetRayTracingPipelineStackSizeKHR: the application's value (0: none since the last bind), and what the
  // driver was last given (the application's plus a lowered pipeline's extraStack, at its trace).
  uint32_t appStackSize = 0, stackSize = 0;
  Arena hostArena{true};  // DispatchInfo blocks and AS entry tables (the side buffer is the queue's)
  // The layer's descriptor sets (one a lowered trace, its dispatchSet), from pools of kDispatchSetsPerPool sets:
  // reset with the recording, destroyed with the command buffer.
  std::vector<VkDescriptorPool> dispatchPools;
  uint32_t dispatchPool = 0, dispatchSetsUsed = 0;  // the pool allocated from, and its sets allocated
  static constexpr uint32_t kDispatchSetsPerPool = 32;
  void releaseDispatchPools(struct DeviceData& dev);
  void fail(const std::string& message);
  void clearRecording(struct DeviceData& dev);  // begin / reset
};

// The side buffer of a queue (DESIGN.md "Side buffer"): one for every lowered trace submitted to it, which a
// barrier before each such trace orders after the one before; a larger one replaces it when a submitted trace
// needs more, the old one kept until the device goes.
struct QueueSide {
  LayerBuffer buffer;
  uint32_t capacity = 0, words = 0;  // slots per word array, words per slot
  std::vector<LayerBuffer> retired;
};

// A submission of the layer's own (a selector build) still in flight: what it uses is released once its fence
// has signalled (reclaimLayerSubmissions, under the device mutex), never waited for inside vkQueueSubmit on the
// queue it went to (a barrier at its end orders that queue's later work after it).
struct PendingBuild {
  VkFence fence = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t family = 0;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  std::vector<LayerBuffer> buffers;
  uint32_t waiters = 0;  // submits on other queues waiting for the fence outside the mutex: not released meanwhile
};

struct Selector {
  LayerBuffer triBlasBuf, aabbBlasBuf;
  VkAccelerationStructureKHR triBlas = VK_NULL_HANDLE, aabbBlas = VK_NULL_HANDLE;
  VkDeviceAddress triBlasAddr = 0, aabbBlasAddr = 0;
  struct Tlas {
    LayerBuffer buf;
    VkAccelerationStructureKHR as;
    VkDeviceAddress address;
    uint32_t records;
    std::shared_ptr<PendingBuild> build;  // its build while in flight (another queue's submit waits for it)
  };
  std::vector<Tlas> built;  // immutable once built; the last is the current one
  uint32_t wanted = 0;      // records asked for by recorded dispatches
  std::vector<std::shared_ptr<PendingBuild>> pending;
};

struct DeviceData {
  VkDevice device = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  InstanceData* instance = nullptr;
  VkuDeviceDispatchTable vt{};
  PFN_vkSetDeviceLoaderData setLoaderData = nullptr;
  bool emulate = false;  // SER emulated on this device and enabled by the application
  bool rayQuery = false, positionFetch = false;
  uint32_t groupDevices = 1;  // physical devices of the device group (VkDeviceGroupDeviceCreateInfo)
  VkPhysicalDeviceProperties props{};
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtProps{};
  VkPhysicalDeviceAccelerationStructurePropertiesKHR asProps{};
  VkPhysicalDeviceMemoryProperties memProps{};
  // The set layout of the layer's set (binding 0: a uniform buffer, every ray tracing stage).
  VkDescriptorSetLayout dispatchSetLayout = VK_NULL_HANDLE;
  bool fastPath = true;  // the instance's setting
  uint32_t indirectHitRecords = kDefaultIndirectHitRecords;  // the instance's setting

  std::mutex mu;  // guards everything below
  std::unordered_map<VkShaderModule, std::vector<uint32_t>> modules;
  std::unordered_map<VkPipelineLayout, LayoutInfo> layouts;
  std::unordered_map<VkPipeline, PipelineInfo> pipelines;
  std::unordered_map<VkBuffer, BufferInfo> buffers;
  std::map<VkDeviceAddress, VkBuffer> byAddress;  // interval starts; see tracking_buffers.cpp
  VkDeviceSize maxBufferSize = 0;
  std::unordered_map<VkAccelerationStructureKHR, AccelInfo> accels;
  std::unordered_map<VkDescriptorSetLayout, SetLayoutPtr> setLayouts;
  std::unordered_map<VkDescriptorSet, std::shared_ptr<SetContents>> sets;
  std::unordered_map<VkDescriptorPool, std::unordered_set<VkDescriptorSet>> poolSets;
  std::unordered_map<VkDescriptorUpdateTemplate, TemplateInfo> templates;
  std::unordered_map<VkCommandBuffer, std::unique_ptr<CmdState>> cmds;
  std::unordered_map<VkCommandPool, std::unordered_set<VkCommandBuffer>> pools;
  std::unordered_map<VkQueue, uint32_t> queueFamilies;
  std::unordered_map<VkQueue, QueueSide> sides;
  uint32_t launchLimit = 0;  // the maxRayDispatchInvocationCount the layer reports (an indirect trace's capacity)
  std::unordered_map<uint32_t, VkCommandPool> layerPools;  // per queue family, for the selector builds
  Selector selector;

  CmdState* cmd(VkCommandBuffer cb);  // null when the command buffer is not known
  // Finds a buffer holding [address, address + size) created with every usage bit of `need` (as the driver got
  // it: the layer adds TRANSFER_SRC to some, tracking_buffers.cpp): false when no tracked buffer does.
  bool resolveAddress(VkDeviceAddress address, VkDeviceSize size, VkBuffer& buffer, VkDeviceSize& offset,
                      VkBufferUsageFlags2 need = 0) const;
};


InstanceData* instanceOf(const void* dispatchable);
DeviceData* deviceOf(const void* dispatchable);
void registerInstance(VkInstance, std::unique_ptr<InstanceData>);
void unregisterInstance(VkInstance);
void registerDevice(VkDevice, std::unique_ptr<DeviceData>);
void unregisterDevice(VkDevice);

void layerMessage(const std::string& message);  // "VK_LAYER_SER_emulation: <message>" on stderr
// An Indirect2 trace of the command buffer whose execute found its hit record beyond the selector: reported
// through layerMessage (trace_rays.cpp). Only once the GPU is done with the command buffer (reset, begin, free,
// the device's destruction), with the device mutex held.
void reportBeyondSelector(const DeviceData& dev, const CmdState& cmd);
// The same, and, where the instance has VK_EXT_debug_utils enabled, an error message to the application's
// messengers (vkSubmitDebugUtilsMessageEXT, message id name kMessageIdName).
void layerMessage(const InstanceData* inst, const std::string& message);
inline constexpr const char* kMessageIdName = "VK_LAYER_SER_emulation";
std::string hex(uint64_t value);                  // "0x..."

}  // namespace serlayer::rt

// Command buffer state: bound ray tracing pipeline and descriptor sets, recorded dispatches, per-dispatch
// memory, and failures reported at vkEndCommandBuffer.
#include "runtime/intercepts.h"
#include "runtime/state.h"

namespace serlayer::rt {

void CmdState::fail(const std::string& message) {
  if (!failed) failMessage = message;
  failed = true;
}

void CmdState::clearRecording(DeviceData& dev) {
  reportBeyondSelector(dev, *this);  // before its DispatchInfo blocks are reused
  failed = false;
  failMessage.clear();
  rtPipeline = VK_NULL_HANDLE;
  appStackSize = stackSize = 0;
  rtSets.clear();
  rtPushed.clear();
  dispatches.clear();
  secondaries.clear();
  tlas.clear();
  simultaneousUse = false;
  layerCommands = 0;
  // The GPU is done with the command buffer (reset/begin rules), so its memory and sets can be reused.
  hostArena.rewind();
  for (VkDescriptorPool p : dispatchPools) dev.vt.ResetDescriptorPool(dev.device, p, 0);
  dispatchPool = dispatchSetsUsed = 0;
}

void CmdState::releaseDispatchPools(DeviceData& dev) {
  for (VkDescriptorPool p : dispatchPools) dev.vt.DestroyDescriptorPool(dev.device, p, nullptr);
  dispatchPools.clear();
  dispatchPool = dispatchSetsUsed = 0;
}

namespace {

bool recordsLoweredTrace(DeviceData& dev, const CmdState& c) {
  if (!c.dispatches.empty()) return true;
  for (const CmdState::Secondary& s : c.secondaries)
    if (const CmdState* sc = dev.cmd(s.cb); sc && sc != &c && recordsLoweredTrace(dev, *sc)) return true;
  return false;
}

void destroyCmd(DeviceData& dev, VkCommandBuffer cb) {
  auto it = dev.cmds.find(cb);
  if (it == dev.cmds.end()) return;
  reportBeyondSelector(dev, *it->second);
  it->second->hostArena.release(dev);
  it->second->releaseDispatchPools(dev);
  dev.cmds.erase(it);
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL CreateCommandPool(VkDevice device, const VkCommandPoolCreateInfo* ci,
                                                 const VkAllocationCallbacks* alloc, VkCommandPool* out) {
  DeviceData* dev = deviceOf(device);
  VkResult r = dev->vt.CreateCommandPool(device, ci, alloc, out);
  if (r != VK_SUCCESS) return r;
  std::lock_guard lock(dev->mu);
  dev->pools[*out];
  return r;
}

VKAPI_ATTR void VKAPI_CALL DestroyCommandPool(VkDevice device, VkCommandPool pool, const VkAllocationCallbacks* alloc) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    for (VkCommandBuffer cb : dev->pools[pool]) destroyCmd(*dev, cb);
    dev->pools.erase(pool);
  }
  dev->vt.DestroyCommandPool(device, pool, alloc);
}

VKAPI_ATTR VkResult VKAPI_CALL ResetCommandPool(VkDevice device, VkCommandPool pool, VkCommandPoolResetFlags flags) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    for (VkCommandBuffer cb : dev->pools[pool])
      if (CmdState* c = dev->cmd(cb)) {
        c->clearRecording(*dev);
        if (flags & VK_COMMAND_POOL_RESET_RELEASE_RESOURCES_BIT) c->hostArena.release(*dev);
      }
  }
  return dev->vt.ResetCommandPool(device, pool, flags);
}

VKAPI_ATTR VkResult VKAPI_CALL AllocateCommandBuffers(VkDevice device, const VkCommandBufferAllocateInfo* ai,
                                                      VkCommandBuffer* out) {
  DeviceData* dev = deviceOf(device);
  VkResult r = dev->vt.AllocateCommandBuffers(device, ai, out);
  if (r != VK_SUCCESS) return r;
  std::lock_guard lock(dev->mu);
  for (uint32_t i = 0; i < ai->commandBufferCount; ++i) {
    auto c = std::make_unique<CmdState>();
    c->pool = ai->commandPool;
    dev->cmds[out[i]] = std::move(c);
    dev->pools[ai->commandPool].insert(out[i]);
  }
  return r;
}

VKAPI_ATTR void VKAPI_CALL FreeCommandBuffers(VkDevice device, VkCommandPool pool, uint32_t n,
                                              const VkCommandBuffer* cbs) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    for (uint32_t i = 0; i < n; ++i) {
      if (!cbs[i]) continue;
      destroyCmd(*dev, cbs[i]);
      dev->pools[pool].erase(cbs[i]);
    }
  }
  dev->vt.FreeCommandBuffers(device, pool, n, cbs);
}

VKAPI_ATTR VkResult VKAPI_CALL BeginCommandBuffer(VkCommandBuffer cb, const VkCommandBufferBeginInfo* bi) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    if (CmdState* c = dev->cmd(cb)) {
      c->clearRecording(*dev);  // begin resets implicitly
      c->simultaneousUse = bi && (bi->flags & VK_COMMAND_BUFFER_USAGE_SIMULTANEOUS_USE_BIT);
    }
  }
  return dev->vt.BeginCommandBuffer(cb, bi);
}

VKAPI_ATTR VkResult VKAPI_CALL EndCommandBuffer(VkCommandBuffer cb) {
  DeviceData* dev = deviceOf(cb);
  VkResult r = dev->vt.EndCommandBuffer(cb);
  std::lock_guard lock(dev->mu);
  CmdState* c = dev->cmd(cb);
  // Each trace's DispatchInfo and AS entries are written at every submit (submit.cpp): an execution still pending
  // would read the next submission's (its side buffer, another queue's), and both would share one side buffer.
  if (c && !c->failed && c->simultaneousUse && recordsLoweredTrace(*dev, *c))
    c->fail("VK_COMMAND_BUFFER_USAGE_SIMULTANEOUS_USE_BIT with a trace of an SER pipeline is not supported (the "
            "emulation writes each trace's dispatch memory at the submit, which a pending execution still reads)");
  if (c && c->failed) {
    layerMessage(dev->instance, c->failMessage);
    return VK_ERROR_UNKNOWN;
  }
  return r;
}

VKAPI_ATTR VkResult VKAPI_CALL ResetCommandBuffer(VkCommandBuffer cb, VkCommandBufferResetFlags flags) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    if (CmdState* c = dev->cmd(cb)) {
      c->clearRecording(*dev);
      if (flags & VK_COMMAND_BUFFER_RESET_RELEASE_RESOURCES_BIT) c->hostArena.release(*dev);
    }
  }
  return dev->vt.ResetCommandBuffer(cb, flags);
}

VKAPI_ATTR void VKAPI_CALL CmdBindPipeline(VkCommandBuffer cb, VkPipelineBindPoint bp, VkPipeline pipeline) {
  DeviceData* dev = deviceOf(cb);
  if (bp == VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR) {
    std::lock_guard lock(dev->mu);
    if (CmdState* c = dev->cmd(cb)) {
      c->rtPipeline = pipeline;
      c->stackSize = 0;  // a pipeline with a static stack size replaces the dynamic one: give it again
    }
  }
  dev->vt.CmdBindPipeline(cb, bp, pipeline);
}

VKAPI_ATTR void VKAPI_CALL CmdSetRayTracingPipelineStackSizeKHR(VkCommandBuffer cb, uint32_t size) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    if (CmdState* c = dev->cmd(cb)) c->appStackSize = c->stackSize = size;  // raised at a lowered trace
  }
  dev->vt.CmdSetRayTracingPipelineStackSizeKHR(cb, size);
}

namespace {

void noteBoundSets(DeviceData& dev, VkCommandBuffer cb, uint32_t first, uint32_t n, const VkDescriptorSet* sets) {
  std::lock_guard lock(dev.mu);
  CmdState* c = dev.cmd(cb);
  if (!c) return;
  if (c->rtSets.size() < first + n) c->rtSets.resize(first + n, VK_NULL_HANDLE);
  for (uint32_t i = 0; i < n; ++i) {
    c->rtSets[first + i] = sets[i];
    c->rtPushed.erase(first + i);
  }
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL CmdBindDescriptorSets(VkCommandBuffer cb, VkPipelineBindPoint bp, VkPipelineLayout layout,
                                                 uint32_t first, uint32_t n, const VkDescriptorSet* sets,
                                                 uint32_t nd, const uint32_t* dyn) {
  DeviceData* dev = deviceOf(cb);
  if (bp == VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR) noteBoundSets(*dev, cb, first, n, sets);
  dev->vt.CmdBindDescriptorSets(cb, bp, layout, first, n, sets, nd, dyn);
}

// maintenance6: the bind points are those of the stages (VkBindDescriptorSetsInfo::stageFlags).
VKAPI_ATTR void VKAPI_CALL CmdBindDescriptorSets2(VkCommandBuffer cb, const VkBindDescriptorSetsInfo* info) {
  DeviceData* dev = deviceOf(cb);
  if (info->stageFlags & kRtStages) noteBoundSets(*dev, cb, info->firstSet, info->descriptorSetCount, info->pDescriptorSets);
  dev->vt.CmdBindDescriptorSets2(cb, info);
}

VKAPI_ATTR void VKAPI_CALL CmdBindDescriptorSets2KHR(VkCommandBuffer cb, const VkBindDescriptorSetsInfo* info) {
  DeviceData* dev = deviceOf(cb);
  if (info->stageFlags & kRtStages) noteBoundSets(*dev, cb, info->firstSet, info->descriptorSetCount, info->pDescriptorSets);
  dev->vt.CmdBindDescriptorSets2KHR(cb, info);
}

VKAPI_ATTR void VKAPI_CALL CmdExecuteCommands(VkCommandBuffer cb, uint32_t n, const VkCommandBuffer* secondaries) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    if (CmdState* c = dev->cmd(cb))
      for (uint32_t i = 0; i < n; ++i) {
        c->secondaries.push_back({secondaries[i], c->tlas});
        // What the secondary built is built for the rest of this recording too.
        if (const CmdState* s = dev->cmd(secondaries[i]))
          for (const auto& [as, copy] : s->tlas) c->tlas[as] = copy;
      }
  }
  dev->vt.CmdExecuteCommands(cb, n, secondaries);
}

}  // namespace serlayer::rt

// Everything the layer owns on a device, released at vkDestroyDevice (the application has waited for
// the device to be idle: VUID-vkDestroyDevice-device-05137).
#include "runtime/state.h"

namespace serlayer::rt {

void destroySelector(DeviceData& dev);  // selector.cpp

void destroyDeviceState(DeviceData& dev) {
  std::lock_guard lock(dev.mu);
  for (auto& [cb, c] : dev.cmds) {
    reportBeyondSelector(dev, *c);
    c->hostArena.release(dev);
    c->releaseDispatchPools(dev);
  }
  dev.cmds.clear();
  for (auto& [q, side] : dev.sides) {
    destroyLayerBuffer(dev, side.buffer);
    for (LayerBuffer& b : side.retired) destroyLayerBuffer(dev, b);
  }
  dev.sides.clear();
  for (auto& [h, a] : dev.accels) {
    if (a.instances) destroyLayerBuffer(dev, *a.instances);
    for (auto& b : a.retired) destroyLayerBuffer(dev, *b);
  }
  dev.accels.clear();
  dev.pipelines.clear();  // their twins go with the last holder
  dev.layouts.clear();
  if (dev.dispatchSetLayout) dev.vt.DestroyDescriptorSetLayout(dev.device, dev.dispatchSetLayout, nullptr);
  destroySelector(dev);
  for (auto& [family, pool] : dev.layerPools)
    if (pool) dev.vt.DestroyCommandPool(dev.device, pool, nullptr);
  dev.layerPools.clear();
}

}  // namespace serlayer::rt

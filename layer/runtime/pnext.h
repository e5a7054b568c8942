// Temporarily unlinking structs from an application's output pNext chain (restored on destruction).
#pragma once

#include <vulkan/vulkan.h>

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

namespace serlayer::rt {

class ChainUnlinker {
 public:
  ChainUnlinker(void* head, std::span<const VkStructureType> types) {
    auto* prev = static_cast<VkBaseOutStructure*>(head);
    for (VkBaseOutStructure* s = prev->pNext; s; s = s->pNext) saved_.push_back({s, s->pNext});
    saved_.insert(saved_.begin(), {prev, prev->pNext});
    // Relink: each kept node points to the next kept node.
    VkBaseOutStructure* tail = prev;
    for (size_t i = 1; i < saved_.size(); ++i) {
      VkBaseOutStructure* s = saved_[i].first;
      if (std::find(types.begin(), types.end(), s->sType) != types.end()) {
        removed_.push_back(s);
      } else {
        tail->pNext = s;
        tail = s;
      }
    }
    tail->pNext = nullptr;
  }
  ~ChainUnlinker() {
    for (auto& [s, next] : saved_) s->pNext = next;
  }
  const std::vector<VkBaseOutStructure*>& removed() const { return removed_; }

 private:
  std::vector<std::pair<VkBaseOutStructure*, VkBaseOutStructure*>> saved_;
  std::vector<VkBaseOutStructure*> removed_;
};

template <typename T>
const T* findInChain(const void* next, VkStructureType type) {
  for (auto* s = static_cast<const VkBaseInStructure*>(next); s; s = s->pNext)
    if (s->sType == type) return reinterpret_cast<const T*>(s);
  return nullptr;
}

}  // namespace serlayer::rt

// A buffer with its own memory. Host-visible buffers stay mapped; every buffer has a device address
// when the device has buffer device address enabled (acceleration structure inputs, shader records).
#pragma once

#include <cstring>
#include <span>
#include <vector>

#include <volk.h>

namespace ser {

class Device;

enum class MemoryKind { HostVisible, DeviceLocal };

class Buffer {
 public:
  Buffer() = default;
  Buffer(Device& device, VkDeviceSize size, VkBufferUsageFlags usage, MemoryKind kind = MemoryKind::HostVisible);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  VkDeviceAddress address() const { return address_; }
  void* mapped() const { return mapped_; }

  // Host-visible only.
  void write(const void* data, size_t bytes, size_t offset = 0);
  template <typename T>
  void write(std::span<const T> values, size_t offset = 0) { write(values.data(), values.size_bytes(), offset); }
  void fill(uint8_t byte);
  template <typename T>
  std::vector<T> read() const {
    std::vector<T> out(size_ / sizeof(T));
    std::memcpy(out.data(), mapped_, out.size() * sizeof(T));
    return out;
  }

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  VkDeviceAddress address_ = 0;
  void* mapped_ = nullptr;
};

// A host-visible buffer holding `values`.
template <typename T>
Buffer makeBuffer(Device& device, std::span<const T> values, VkBufferUsageFlags usage) {
  Buffer b(device, values.size_bytes() ? values.size_bytes() : 4, usage);
  if (!values.empty()) b.write(values);
  return b;
}

}  // namespace ser

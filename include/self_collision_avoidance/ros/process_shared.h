/// @file
/// One object per process, shared by the nodelets that hold it: made by the first holder, destroyed
/// when the last one lets go (a nodelet manager loads and unloads nodelets at any time).
#pragma once

#include <memory>
#include <mutex>

namespace self_collision_avoidance
{
namespace detail
{
/// The process's slot for a T (one per T, whichever call site asks).
template <class T>
struct ProcessSlot
{
  static ProcessSlot& get()
  {
    static ProcessSlot slot;
    return slot;
  }
  std::mutex mutex;
  std::weak_ptr<T> current;
};
}  // namespace detail

/// The process's T: the one alive, or a new one from make() when there is none. Thread-safe.
template <class T, class Make>
std::shared_ptr<T> processShared(Make make)
{
  detail::ProcessSlot<T>& slot = detail::ProcessSlot<T>::get();
  std::lock_guard<std::mutex> lock(slot.mutex);
  std::shared_ptr<T> object = slot.current.lock();
  if (!object)
  {
    object = make();
    slot.current = object;
  }
  return object;
}

}  // namespace self_collision_avoidance

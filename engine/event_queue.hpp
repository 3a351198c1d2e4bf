// kinema — fixed-capacity FIFO of events between the engine and its caller.
// When the caller does not drain it in time the newest events are dropped and
// counted; the next drain reports the loss as an ERROR event first.
#pragma once
#include <cstddef>
#include <cstdint>

#include "engine/event.hpp"

namespace kinema {

template <size_t Capacity>
class EventQueue {
  static_assert(Capacity > 0, "queue needs room");

 public:
  bool push(const Event& e) {
    if (size_ == Capacity) {
      ++dropped_;
      return false;
    }
    buf_[(head_ + size_) % Capacity] = e;
    ++size_;
    return true;
  }
  /// Moves up to max_events into out; returns how many.
  size_t drain(Event* out, size_t max_events, int64_t t_now_us) {
    size_t n = 0;
    if (dropped_ > 0 && n < max_events) {
      Event e;
      e.cls = EventClass::kError;
      e.t_us = e.t_emit_us = t_now_us;
      e.error = ErrorPayload{SensorId::kImu, ErrorCode::kQueueOverflow, dropped_};
      out[n++] = e;
      dropped_ = 0;
    }
    while (size_ > 0 && n < max_events) {
      out[n++] = buf_[head_];
      head_ = (head_ + 1) % Capacity;
      --size_;
    }
    return n;
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0 && dropped_ == 0; }
  void clear() { head_ = size_ = 0; dropped_ = 0; }

 private:
  Event buf_[Capacity];
  size_t head_ = 0, size_ = 0;
  uint32_t dropped_ = 0;
};

}  // namespace kinema

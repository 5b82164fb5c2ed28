#pragma once
/// @file
/// Single-producer single-consumer byte ring for the UART: one side in an interrupt handler, the other in the
/// main loop. Capacity N - 1 bytes, N a power of two.
///
/// Ordering: each index is written by one side only (head by the producer, tail by the consumer) and read by
/// the other with acquire; the writer publishes it with release after the byte itself, so a consumer that
/// sees the new head also sees the byte, and a producer that sees the new tail may overwrite the freed slot.
/// On the Cortex-M3 a std::atomic<std::size_t> is a plain 32-bit load or store with a DMB barrier (lock-free,
/// no libatomic; checked below).
///
/// Discipline on the boards (board/lpc1768/board.cpp and board/mps2/board.cpp alike): an interrupt handler
/// uses a ring directly; every use of a ring from the main loop runs inside a critical section
/// (irq_off()/irq_on()). So the main loop's accesses never interleave with a handler's, even where the main
/// loop takes the handler's side as well (mps2 drains the receiver into g_rx itself; both boards refill the
/// transmitter from g_tx outside its interrupt).

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace ismc::board {

template <std::size_t N> class RingBuffer {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "N must be a power of two");
  static_assert(std::atomic<std::size_t>::is_always_lock_free, "the ring's indices must be lock-free atomics");

 public:
  /// Producer side. False (nothing written) when full.
  bool push(std::uint8_t b) noexcept {
    const std::size_t h = head_.load(std::memory_order_relaxed);  // only the producer writes head
    const std::size_t next = (h + 1) & (N - 1);
    if (next == tail_.load(std::memory_order_acquire)) return false;
    buf_[h] = b;
    head_.store(next, std::memory_order_release);
    return true;
  }
  /// Consumer side. False (b unchanged) when empty.
  bool pop(std::uint8_t& b) noexcept {
    const std::size_t t = tail_.load(std::memory_order_relaxed);  // only the consumer writes tail
    if (t == head_.load(std::memory_order_acquire)) return false;
    b = buf_[t];
    tail_.store((t + 1) & (N - 1), std::memory_order_release);
    return true;
  }
  /// Bytes queued (exact for the side that calls it; the other side may only have added or removed some).
  std::size_t size() const noexcept {
    return (head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire)) & (N - 1);
  }
  std::size_t free() const noexcept { return N - 1 - size(); }

 private:
  std::uint8_t buf_[N] = {};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
};

}  // namespace ismc::board

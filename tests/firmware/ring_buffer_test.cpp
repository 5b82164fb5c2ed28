// The UART ring of the boards (firmware/board/common/ring_buffer.hpp): a single-producer single-consumer
// queue. Checked on the host with two threads, one pushing a long pseudo-random byte sequence (retrying when
// full) and one popping it: every byte arrives, once, in order. Also the capacity (N - 1) and the
// empty/full answers in one thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#include "../../firmware/board/common/ring_buffer.hpp"

namespace ismc::board {
namespace {

std::uint8_t byte_at(std::size_t i) {
  // A sequence with no short period, so that a lost, repeated or reordered byte shows.
  std::uint32_t x = static_cast<std::uint32_t>(i) * 2654435761u;
  x ^= x >> 15;
  return static_cast<std::uint8_t>(x);
}

TEST(RingBuffer, CapacityIsNMinusOneAndEmptyAndFullAreRefused) {
  RingBuffer<8> r;
  std::uint8_t b = 0xAA;
  EXPECT_FALSE(r.pop(b));
  EXPECT_EQ(b, 0xAA);
  EXPECT_EQ(r.size(), 0u);
  EXPECT_EQ(r.free(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(r.push(static_cast<std::uint8_t>(i)));
  EXPECT_FALSE(r.push(99));
  EXPECT_EQ(r.size(), 7u);
  EXPECT_EQ(r.free(), 0u);
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(r.pop(b));
    EXPECT_EQ(b, i);
  }
  EXPECT_FALSE(r.pop(b));
  // Wrap-around: the indices pass the end of the buffer many times.
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(r.push(static_cast<std::uint8_t>(k)));
    ASSERT_TRUE(r.pop(b));
    EXPECT_EQ(b, static_cast<std::uint8_t>(k));
  }
}

TEST(RingBuffer, TwoThreadsPassALongSequenceIntactAndInOrder) {
  constexpr std::size_t kBytes = 4'000'000;
  static RingBuffer<512> ring;  // the receive ring's size on both boards
  std::atomic<bool> go{false};
  std::thread producer([&] {
    while (!go.load()) {
    }
    for (std::size_t i = 0; i < kBytes;)
      if (ring.push(byte_at(i))) ++i;
  });
  std::size_t received = 0, mismatches = 0, first_mismatch = kBytes;
  std::thread consumer([&] {
    while (!go.load()) {
    }
    std::uint8_t b;
    while (received < kBytes)
      if (ring.pop(b)) {
        if (b != byte_at(received)) {
          if (mismatches == 0) first_mismatch = received;
          ++mismatches;
        }
        ++received;
      }
  });
  go.store(true);
  producer.join();
  consumer.join();
  EXPECT_EQ(received, kBytes);
  EXPECT_EQ(mismatches, 0u) << "first at byte " << first_mismatch;
  std::uint8_t b;
  EXPECT_FALSE(ring.pop(b));
  EXPECT_EQ(ring.size(), 0u);
}

}  // namespace
}  // namespace ismc::board

// The link's frame decoder (link/frame.hpp) and every message's decoder (link/messages.hpp) on any byte
// stream. Checked against an independent reading of the same bytes: every non-empty run between two 0x00
// ends in exactly one of frames_ok, crc_errors, length_errors, oversize, and it is a frame exactly when its
// COBS decoding (written out here block by block) is complete, its length byte matches and its CRC (crc16 over the body) matches;
// the frame then has that type, sequence number and payload. Each accepted frame goes through the sequence
// filter (numbers 1..32767 ahead are new, anything else is dropped) and through every message decoder: a
// decoder accepts exactly the frames of its type and size, and what it read writes back to a payload that
// decodes and writes the same bytes again.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "ismc/link/crc16.hpp"
#include "ismc/link/frame.hpp"
#include "ismc/link/messages.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace ismc::link;

template <typename M> void check_decoder(const FrameView& f) {
  M m;
  const bool ok = decode_message(f, m);
  const bool expected = f.type == static_cast<std::uint8_t>(M::kType) && f.len == M::kSize;
  ISMC_FUZZ_CHECK(ok == expected, "type 0x%02x len %u: decode %d, expected %d", f.type, f.len, ok, expected);
  if (!ok) return;
  std::uint8_t w1[kMaxWireFrame], w2[kMaxWireFrame];
  const std::size_t n1 = encode_message(m, f.seq, w1, sizeof w1);
  ISMC_FUZZ_CHECK(n1 > 0, "type 0x%02x: a decoded message does not encode", f.type);
  FrameDecoder d;
  bool got = false;
  for (std::size_t i = 0; i < n1; ++i) got = d.push(w1[i]) || got;
  ISMC_FUZZ_CHECK(got, "type 0x%02x: an encoded message does not decode as a frame", f.type);
  M again;
  ISMC_FUZZ_CHECK(decode_message(d.frame(), again), "type 0x%02x: re-encoded message refused", f.type);
  const std::size_t n2 = encode_message(again, f.seq, w2, sizeof w2);
  ISMC_FUZZ_CHECK(n1 == n2 && std::memcmp(w1, w2, n1) == 0, "type 0x%02x: write(read(write(m))) differs", f.type);
}

void check_all_decoders(const FrameView& f) {
  check_decoder<Hello>(f);
  check_decoder<SetParam>(f);
  check_decoder<SelectLaw>(f);
  check_decoder<SetReference>(f);
  check_decoder<SetTrajectory>(f);
  check_decoder<Start>(f);
  check_decoder<SetSensing>(f);
  check_decoder<Stop>(f);
  check_decoder<Rearm>(f);
  check_decoder<PilSample>(f);
  check_decoder<SetCalibration>(f);
  check_decoder<GetCounters>(f);
  check_decoder<Heartbeat>(f);
  check_decoder<Ack>(f);
  check_decoder<HelloReply>(f);
  check_decoder<Telemetry>(f);
  check_decoder<FaultReport>(f);
  check_decoder<PilDuties>(f);
  check_decoder<Counters>(f);
}

/// What the run of bytes between two delimiters is, read independently of the streaming decoder.
enum class Verdict { ok, crc, length, oversize };

Verdict judge(const std::vector<std::uint8_t>& run, std::vector<std::uint8_t>& raw) {
  // COBS (Cheshire and Baker 1999) decoded block by block: a code byte k is followed by k - 1 data bytes and
  // stands for a 0x00 after them, except for k = 0xFF and for the last block.
  raw.clear();
  bool complete = true;
  for (std::size_t r = 0; r < run.size() && complete;) {
    const std::uint8_t code = run[r++];
    for (int k = 1; k < code; ++k) {
      if (r >= run.size()) {
        complete = false;
        break;
      }
      raw.push_back(run[r++]);
    }
    if (complete && code != 0xFF && r < run.size()) raw.push_back(0);
  }
  // The decoder keeps at most kMaxRawFrame bytes: more is oversize, whatever else is wrong.
  if (raw.size() > kMaxRawFrame) return Verdict::oversize;
  if (!complete) return Verdict::length;
  const std::size_t n = raw.size();
  if (n < kHeaderBytes + kCrcBytes || raw[3] != n - kHeaderBytes - kCrcBytes) return Verdict::length;
  const std::size_t body = n - kCrcBytes;
  const auto rx = static_cast<std::uint16_t>(raw[body] | (raw[body + 1] << 8));
  return crc16(raw.data(), body) == rx ? Verdict::ok : Verdict::crc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder dec;
  SequenceFilter seq;
  bool synced = false;
  std::uint16_t last = 0;
  std::uint32_t dropped = 0;
  FrameCounters want{};
  std::vector<std::uint8_t> run, raw;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t b = data[i];
    const bool got = dec.push(b);
    if (b != 0) {
      run.push_back(b);
      ISMC_FUZZ_CHECK(!got, "a frame completed on a byte that is not a delimiter (byte %zu)", i);
      continue;
    }
    if (run.empty()) {
      ISMC_FUZZ_CHECK(!got, "a frame from an empty run (byte %zu)", i);
      continue;
    }
    const Verdict v = judge(run, raw);
    run.clear();
    ISMC_FUZZ_CHECK(got == (v == Verdict::ok), "byte %zu: decoder %d, independent verdict %d", i, got,
                    static_cast<int>(v));
    switch (v) {
      case Verdict::ok: ++want.frames_ok; break;
      case Verdict::crc: ++want.crc_errors; break;
      case Verdict::length: ++want.length_errors; break;
      case Verdict::oversize: ++want.oversize; break;
    }
    if (!got) continue;
    const FrameView& f = dec.frame();
    ISMC_FUZZ_CHECK(f.type == raw[0] && f.seq == (raw[1] | raw[2] << 8) && f.len == raw[3] &&
                        std::memcmp(f.payload, raw.data() + kHeaderBytes, f.len) == 0,
                    "frame fields differ from the bytes at byte %zu", i);
    // The sequence filter against its rule written out.
    const auto ahead = static_cast<std::uint16_t>(f.seq - last);
    const bool fresh = !synced || (ahead != 0 && ahead < 0x8000u);
    ISMC_FUZZ_CHECK(seq.accept(f.seq) == fresh, "seq %u after %u", f.seq, last);
    if (fresh) {
      synced = true;
      last = f.seq;
    } else {
      ++dropped;
    }
    ISMC_FUZZ_CHECK(seq.dropped() == dropped && seq.last() == last, "sequence filter counters");
    check_all_decoders(f);
  }
  const FrameCounters& c = dec.counters();
  ISMC_FUZZ_CHECK(c.frames_ok == want.frames_ok && c.crc_errors == want.crc_errors &&
                      c.length_errors == want.length_errors && c.oversize == want.oversize &&
                      c.bytes == static_cast<std::uint32_t>(size),
                  "counters ok %u/%u crc %u/%u length %u/%u oversize %u/%u", c.frames_ok, want.frames_ok,
                  c.crc_errors, want.crc_errors, c.length_errors, want.length_errors, c.oversize, want.oversize);
  return 0;
}

#pragma once
/// @file
/// The board support interface: everything the application needs from a board, and nothing else.
/// Two implementations: board/lpc1768 (the paper's NXP LPC1768, Section 5.2) and board/mps2 (QEMU's
/// mps2-an385 Cortex-M3, with a simulated converter and PWM for processor-in-the-loop runs).
/// All functions are noexcept, allocate nothing and may be called only after init() (except the ones marked).
/// The application never touches a register; a board never includes application headers.

#include <cstddef>
#include <cstdint>

namespace ismc::hal {

/// Joints the boards wire up (ADC channels 0-5, PWM channels 1-6).
inline constexpr int kJoints = 6;

enum class ResetCause : std::uint8_t { power_on = 0, external = 1, watchdog = 2, brownout = 3, software = 4, unknown = 255 };

struct BoardInfo {
  const char* name;          ///< "lpc1768" or "mps2-an385"
  std::uint8_t board_id;     ///< 0: LPC1768, 1: MPS2-AN385 (link::HelloReply::board)
  std::uint32_t core_hz;     ///< core clock after init()
  std::uint32_t counter_hz;  ///< rate of cost_now()'s counter
  /// cost_now() ticks times cost_num / cost_den is the cost in cost units: cycles on the LPC1768 (DWT cycle
  /// counter, 1/1); instructions on mps2 under QEMU -icount shift=6 (25 MHz SysTick, 1.6 ticks per
  /// instruction, 5/8).
  std::uint32_t cost_num, cost_den;
  bool cost_is_instructions;
  bool physical_outputs;     ///< true: pwm_write drives motors (kept at zero in PIL mode)
  std::uint16_t adc_full_scale;  ///< largest converter count (4095 for 12 bits)
};

// --- start-up ---------------------------------------------------------------------------------------------
/// Clock, pins, time base, UART, converter; every output off. Call once, first.
void init() noexcept;
const BoardInfo& info() noexcept;
/// What caused the last reset (read at init()).
ResetCause reset_cause() noexcept;

// --- time -------------------------------------------------------------------------------------------------
/// Free-running microseconds since init() (wraps after about 71 minutes).
std::uint32_t micros() noexcept;
/// Free-running cost counter (see BoardInfo::cost_num); differences are exact modulo 2^32.
std::uint32_t cost_now() noexcept;

// --- control tick -----------------------------------------------------------------------------------------
/// Starts a timer interrupt at rate_hz (1..5000); false if the rate cannot be made. Each interrupt increments
/// tick_count().
bool tick_start(std::uint32_t rate_hz) noexcept;
void tick_stop() noexcept;
std::uint32_t tick_count() noexcept;

// --- joint sensors ----------------------------------------------------------------------------------------
/// The latest count of ADC channels 0..kJoints-1 (burst mode: always the newest conversion). Returns false
/// if a channel has not converted since the previous call (stale reading).
bool adc_read(std::uint16_t counts[kJoints]) noexcept;
/// PIL: the next adc_read returns these counts instead of a conversion (the simulated converter of mps2 holds
/// them until the next call; the LPC1768 uses them for one read).
void adc_inject(const std::uint16_t counts[kJoints]) noexcept;

// --- drives -----------------------------------------------------------------------------------------------
/// Duty in [-1, 1] per joint: |duty| as the PWM ratio, the sign on the joint's direction pin. Values outside
/// [-1, 1] are clipped, non-finite ones give 0.
void pwm_write(const float duty[kJoints]) noexcept;
/// All duties to zero at once (also from fault handlers).
void pwm_off() noexcept;
/// The duties last written (mps2: the simulated PWM's registers).
void pwm_read(float duty[kJoints]) noexcept;

// --- link UART (interrupt-driven ring buffers) --------------------------------------------------------------
/// Copies up to cap received bytes; returns how many.
std::size_t uart_read(std::uint8_t* dst, std::size_t cap) noexcept;
/// Queues n bytes; returns false (and queues nothing) if they do not fit.
bool uart_write(const std::uint8_t* src, std::size_t n) noexcept;
/// Bytes lost because the receive buffer was full.
std::uint32_t uart_rx_overflows() noexcept;

// --- watchdog ---------------------------------------------------------------------------------------------
/// Starts the watchdog: a reset unless watchdog_feed() is called at least every timeout_ms.
void watchdog_start(std::uint32_t timeout_ms) noexcept;
void watchdog_feed() noexcept;

// --- debug console and self-test (semihosting on mps2; absent on the LPC1768) ---------------------------------
/// Text to the debug console (no-op without one).
void debug_write(const char* s) noexcept;
/// Whether the image was started to run its self-test (mps2: "selftest" on the semihosting command line).
bool selftest_requested() noexcept;
/// Ends the program with an exit code (mps2: semihosting exit, QEMU returns it; LPC1768: system reset).
[[noreturn]] void exit(int code) noexcept;

// --- idle -------------------------------------------------------------------------------------------------
/// Called by the main loop after each pass: sleeps until the next interrupt (WFI) unless a received byte is
/// waiting or tick_count() differs from ticks_seen, with interrupts masked around that check so that an
/// interrupt bringing work cannot slip in between the check and the sleep. mps2: a periodic wake-up (50 ms)
/// bounds the sleep, so the watchdog is fed and the link timeout checked; under QEMU this is what lets the
/// emulator serve its serial socket promptly instead of running the polling loop (docs/pil.md). LPC1768:
/// returns at once (the main loop keeps polling).
void idle(std::uint32_t ticks_seen) noexcept;
/// Interrupts off/on around short critical sections.
void irq_disable() noexcept;
void irq_enable() noexcept;

}  // namespace ismc::hal

// Board support for QEMU's mps2-an385 (ARM AN385: a Cortex-M3 with CMSDK APB peripherals, 25 MHz).
// - UART0: CMSDK APB UART at 0x40004000 (ARM DDI 0479, Cortex-M System Design Kit TRM, §4.3), receive and
//   transmit interrupts (IRQ 0 and 1) into ring buffers. In QEMU the serial back end (a socket or a pipe)
//   carries the PIL link.
// - Time and cost: SysTick runs free from the 25 MHz core clock with the full 24-bit reload; its wrap
//   interrupt extends it to 32 bits. Under `-icount shift=6` QEMU advances virtual time by 64 ns per
//   instruction, i.e. 1.6 SysTick ticks, so ticks * 5 / 8 is the exact instruction count of a code span.
// - Control tick: CMSDK APB timer 0 at 0x40000000 (DDI 0479 §4.2), IRQ 8.
// - Watchdog: CMSDK APB watchdog at 0x40008000 (DDI 0479 §4.4): the first time-out raises NMI (outputs off),
//   the second resets the machine; so the load value is half the requested time-out.
// - Joint converter and PWM are simulated: adc_read returns the counts last injected (the PIL link's, or the
//   self-test's), pwm_write stores the duties for pwm_read. Nothing drives a motor here.
// - Semihosting (ARM "Semihosting for AArch32 and AArch64", v2.0): debug text (SYS_WRITE0), the command
//   line (SYS_GET_CMDLINE) that asks for the self-test, the exit code (SYS_EXIT_EXTENDED).
#include <cmath>
#include <cstdint>
#include <cstring>

#include "board/common/cortex_m3.hpp"
#include "board/common/ring_buffer.hpp"
#include "board/common/runtime.hpp"
#include "hal/hal.hpp"
#include "ismc/core/fast_math.hpp"

namespace ismc::board {
namespace {

constexpr std::uint32_t kCoreHz = 25000000;

// CMSDK APB UART (DDI 0479 §4.3.3, Table 4-9).
constexpr std::uintptr_t kUart0 = 0x40004000;
constexpr std::uintptr_t kUartData = kUart0 + 0x00;
constexpr std::uintptr_t kUartState = kUart0 + 0x04;  ///< bit 0 TX full, bit 1 RX full
constexpr std::uintptr_t kUartCtrl = kUart0 + 0x08;   ///< bit 0 TX enable, 1 RX enable, 2 TX int, 3 RX int
constexpr std::uintptr_t kUartIntStatus = kUart0 + 0x0C;  ///< write 1 to clear: bit 0 TX, bit 1 RX
constexpr std::uintptr_t kUartBaudDiv = kUart0 + 0x10;
constexpr unsigned kUart0RxIrq = 0, kUart0TxIrq = 1;

// CMSDK APB timer 0 (DDI 0479 §4.2.3, Table 4-3).
constexpr std::uintptr_t kTimer0 = 0x40000000;
constexpr std::uintptr_t kTimerCtrl = kTimer0 + 0x00;  ///< bit 0 enable, bit 3 interrupt enable
constexpr std::uintptr_t kTimerValue = kTimer0 + 0x04;
constexpr std::uintptr_t kTimerReload = kTimer0 + 0x08;
constexpr std::uintptr_t kTimerIntClear = kTimer0 + 0x0C;
constexpr unsigned kTimer0Irq = 8;
// CMSDK APB timer 1: the idle wake-up (hal::idle), IRQ 9.
constexpr std::uintptr_t kTimer1 = 0x40001000;
constexpr unsigned kTimer1Irq = 9;
constexpr std::uint32_t kWakeHz = 20;  ///< 50 ms: below the watchdog's 250 ms, the link timeout's resolution
// CMSDK APB dual timer, counter 1 (DDI 0479 §4.5): free-running at kPumpHz with its interrupt off. It exists for
// the emulator: QEMU's CMSDK UART model holds one received byte and does not ask its back end for the next
// when the guest reads it, so the next byte comes in only when QEMU's main loop runs again; with the CPU
// asleep in WFI that is at the next timer deadline. These deadlines bound the wait for each byte to 50 us.
// No interrupt is raised, so no instruction of a control step is spent on it.
constexpr std::uintptr_t kDualTimer1 = 0x40002000;
constexpr std::uint32_t kPumpHz = 20000;

// CMSDK APB watchdog (DDI 0479 §4.4.3, Table 4-13).
constexpr std::uintptr_t kWdog = 0x40008000;
constexpr std::uintptr_t kWdogLoad = kWdog + 0x000;
constexpr std::uintptr_t kWdogControl = kWdog + 0x008;  ///< bit 0 INTEN, bit 1 RESEN
constexpr std::uintptr_t kWdogIntClr = kWdog + 0x00C;   ///< any write clears the interrupt and reloads
constexpr std::uintptr_t kWdogLock = kWdog + 0xC00;     ///< 0x1ACCE551 unlocks, anything else locks
constexpr std::uint32_t kWdogUnlock = 0x1ACCE551;

RingBuffer<512> g_rx;
RingBuffer<1024> g_tx;
volatile std::uint32_t g_rx_overflows = 0;
volatile std::uint32_t g_systick_wraps = 0;
volatile std::uint32_t g_ticks = 0;
/// Simulated converter: mid-scale (every joint near 0 rad with the default calibration) until injected.
std::uint16_t g_adc[hal::kJoints] = {2048, 2048, 2048, 2048, 2048, 2048};
float g_pwm[hal::kJoints] = {};
bool g_selftest = false;

// --- semihosting ---
constexpr int kSysWrite0 = 0x04, kSysGetCmdline = 0x15, kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

int semihost(int op, const void* arg) noexcept {
  register int r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

bool cmdline_has(const char* word) noexcept {
  static char buf[96];
  struct {
    char* p;
    int n;
  } block{buf, sizeof buf - 1};
  if (semihost(kSysGetCmdline, &block) != 0) return false;
  buf[block.n < 0 ? 0 : (block.n < static_cast<int>(sizeof buf) ? block.n : sizeof buf - 1)] = '\0';
  const std::size_t wl = std::strlen(word);
  for (const char* s = buf; *s != '\0'; ++s) {
    const bool start = s == buf || s[-1] == ' ';
    if (start && std::strncmp(s, word, wl) == 0 && (s[wl] == '\0' || s[wl] == ' ')) return true;
  }
  return false;
}

void uart_kick_tx() noexcept {
  // Move queued bytes into the transmitter while it has room; the TX interrupt continues.
  std::uint8_t b;
  while ((reg(kUartState) & 1u) == 0 && g_tx.pop(b)) reg(kUartData) = b;
}

}  // namespace
}  // namespace ismc::board

using namespace ismc::board;

/// Moves every received byte into the ring buffer. The interrupt status is cleared before the data register
/// is drained: a byte that arrives after the last read raises the interrupt again. (Clearing it after the
/// drain loses that byte's interrupt, and with a one-byte receive buffer the UART then never receives again.)
void uart_drain_rx() noexcept {
  reg(kUartIntStatus) = 2u;
  while ((reg(kUartState) & 2u) != 0) {
    const auto b = static_cast<std::uint8_t>(reg(kUartData));
    if (!g_rx.push(b)) g_rx_overflows = g_rx_overflows + 1;
  }
}

extern "C" void UART0RX_IRQHandler() noexcept { uart_drain_rx(); }

extern "C" void UART0TX_IRQHandler() noexcept {
  reg(kUartIntStatus) = 1u;
  uart_kick_tx();
}

extern "C" void SysTick_Handler() noexcept { g_systick_wraps = g_systick_wraps + 1; }

extern "C" void TIMER1_IRQHandler() noexcept { reg(kTimer1 + 0x0C) = 1u; }

extern "C" void TIMER0_IRQHandler() noexcept {
  reg(kTimerIntClear) = 1u;
  g_ticks = g_ticks + 1;
}

/// First watchdog time-out: outputs off and wait for the second, which resets.
extern "C" void NMI_Handler() noexcept {
  ismc::hal::pwm_off();
  for (;;) {
  }
}

namespace ismc::hal {

namespace {
const BoardInfo kInfo{"mps2-an385", 1, board::kCoreHz, board::kCoreHz, 5, 8, true, false, 4095};
}

void init() noexcept {
  irq_off();
  // SysTick: free-running over the full 24 bits from the core clock, wrap interrupt at the lowest priority.
  reg(core::kSysTickLoad) = 0x00FFFFFFu;
  reg(core::kSysTickVal) = 0;
  reg(core::kScbShpr3) = (reg(core::kScbShpr3) & 0x00FFFFFFu) | (0xE0u << 24);
  reg(core::kSysTickCtrl) = 0x7u;  // ENABLE | TICKINT | CLKSOURCE (core clock)
  // UART0: 115200 baud nominal (QEMU ignores the rate but needs a divider >= 16 to transmit).
  reg(kUartBaudDiv) = kCoreHz / 115200;
  reg(kUartCtrl) = 0x1u | 0x2u | 0x4u | 0x8u;
  nvic_enable(kUart0RxIrq, 0x40);
  nvic_enable(kUart0TxIrq, 0x40);
  g_selftest = cmdline_has("selftest");
  // Timer 1: the idle wake-up (its registers at the offsets of timer 0's).
  reg(kTimer1 + 0x00) = 0;
  reg(kTimer1 + 0x08) = kCoreHz / kWakeHz - 1;
  reg(kTimer1 + 0x04) = kCoreHz / kWakeHz - 1;
  reg(kTimer1 + 0x0C) = 1u;
  nvic_enable(kTimer1Irq, 0xC0);
  reg(kTimer1 + 0x00) = 0x1u | 0x8u;
  // Dual timer counter 1: Load, then Control = enable (bit 7) | periodic (bit 6) | 32-bit (bit 1), no
  // interrupt enable (bit 5), prescale 1.
  reg(kDualTimer1 + 0x00) = kCoreHz / kPumpHz - 1;
  reg(kDualTimer1 + 0x08) = 0x80u | 0x40u | 0x02u;
  irq_on();
}

void idle(std::uint32_t ticks_seen) noexcept {
  irq_off();
  // WFI wakes on a pending interrupt even while PRIMASK masks it; the handler runs after irq_on().
  if (g_rx.size() == 0 && g_ticks == ticks_seen) __asm volatile("wfi" ::: "memory");
  irq_on();
}

const BoardInfo& info() noexcept { return kInfo; }
ResetCause reset_cause() noexcept { return ResetCause::power_on; }

std::uint32_t cost_now() noexcept {
  std::uint32_t hi, lo;
  do {
    hi = g_systick_wraps;
    lo = 0x00FFFFFFu - (reg(core::kSysTickVal) & 0x00FFFFFFu);
  } while (hi != g_systick_wraps);
  return (hi << 24) + lo;
}

std::uint32_t micros() noexcept { return cost_now() / (kCoreHz / 1000000u); }

bool tick_start(std::uint32_t rate_hz) noexcept {
  if (rate_hz == 0 || rate_hz > 5000) return false;
  reg(kTimerCtrl) = 0;
  reg(kTimerReload) = kCoreHz / rate_hz - 1;
  reg(kTimerValue) = kCoreHz / rate_hz - 1;
  reg(kTimerIntClear) = 1u;
  g_ticks = 0;
  nvic_enable(kTimer0Irq, 0x20);
  reg(kTimerCtrl) = 0x1u | 0x8u;
  return true;
}

void tick_stop() noexcept {
  reg(kTimerCtrl) = 0;
  nvic_disable(kTimer0Irq);
}

std::uint32_t tick_count() noexcept { return g_ticks; }

bool adc_read(std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) counts[i] = g_adc[i];
  return true;
}

void adc_inject(const std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) g_adc[i] = counts[i];
}

void pwm_write(const float duty[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) {
    const float d = duty[i];
    bool clipped = false;
    g_pwm[i] = !math::is_finite(d) ? 0.0f : math::clip_unit(d, clipped);  // from the bits, no soft-float compares
  }
}

void pwm_off() noexcept {
  for (float& d : g_pwm) d = 0.0f;
}

void pwm_read(float duty[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) duty[i] = g_pwm[i];
}

std::size_t uart_read(std::uint8_t* dst, std::size_t cap) noexcept {
  // The main loop's use of a ring is a critical section (ring_buffer.hpp): the drain and the pops.
  irq_off();
  ::uart_drain_rx();  // also here, so that no byte can wait for an interrupt that does not come
  std::size_t n = 0;
  while (n < cap && g_rx.pop(dst[n])) ++n;
  irq_on();
  return n;
}

bool uart_write(const std::uint8_t* src, std::size_t n) noexcept {
  irq_off();
  const bool ok = g_tx.free() >= n;
  if (ok)
    for (std::size_t i = 0; i < n; ++i) g_tx.push(src[i]);
  uart_kick_tx();
  irq_on();
  return ok;
}

std::uint32_t uart_rx_overflows() noexcept { return g_rx_overflows; }

void watchdog_start(std::uint32_t timeout_ms) noexcept {
  reg(kWdogLock) = kWdogUnlock;
  reg(kWdogLoad) = (kCoreHz / 1000u) * timeout_ms / 2u;
  reg(kWdogControl) = 0x3u;  // INTEN | RESEN
  reg(kWdogLock) = 0;
}

void watchdog_feed() noexcept {
  reg(kWdogLock) = kWdogUnlock;
  reg(kWdogIntClr) = 1u;
  reg(kWdogLock) = 0;
}

void debug_write(const char* s) noexcept { semihost(kSysWrite0, s); }

bool selftest_requested() noexcept { return g_selftest; }

[[noreturn]] void exit(int code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  semihost(kSysExitExtended, block);
  for (;;) {
  }
}

void irq_disable() noexcept { irq_off(); }
void irq_enable() noexcept { irq_on(); }

}  // namespace ismc::hal

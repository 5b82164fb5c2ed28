// Board support for the NXP LPC1768 (the paper's board, Section 5.2), from the LPC176x/5x user manual
// UM10360 (registers in registers.hpp with their sections):
// - clock: 12 MHz crystal -> PLL0 (M = 25, N = 2: F_cco = 2 M F_in / N = 300 MHz, §4.5.10) -> CCLK = F_cco / 3
//   = 100 MHz, set up in the order of §4.5.13 with the flash accelerator at 5 CPU clocks first (ch. 5);
//   peripheral clocks (§4.7.3): PWM1 at CCLK, everything else at CCLK / 4 = 25 MHz;
// - control tick: TIMER0 match 0 interrupt at the requested rate (ch. 21); microseconds from TIMER1;
// - cost counter: the Cortex-M3 DWT cycle counter (ARMv7-M ARM §C1.8.8);
// - joint sensors: ADC channels AD0.0-AD0.5 (P0.23-P0.26, P1.30, P1.31) in burst mode at 12.5 MHz ADC clock
//   (ch. 29); pins without pull resistors (ch. 8);
// - drives: PWM1.1-PWM1.6 on P2.0-P2.5, single-edge, 20 kHz (ch. 24); direction pins P0.4-P0.9 (ch. 9);
// - link: UART0 on P0.2 (TXD0) / P0.3 (RXD0), 115200 8N1, receive and transmit interrupts into ring buffers
//   (ch. 14);
// - watchdog: WDT from the 4 MHz IRC with reset on time-out (ch. 28); the reset source from RSID (§3.4.1).
// Pin choice (PWM on port 2, direction on P0.4-P0.9, ADC on the AD0 pins) follows the board's H-bridge
// wiring and leaves P2.10 (ISP entry) and the UART0 pins alone.
#include <cmath>
#include <cstdint>

#include "board/common/cortex_m3.hpp"
#include "board/common/ring_buffer.hpp"
#include "board/common/runtime.hpp"
#include "board/lpc1768/registers.hpp"
#include "hal/hal.hpp"
#include "ismc/core/fast_math.hpp"

namespace ismc::board {
namespace {

using namespace lpc;

constexpr std::uint32_t kCoreHz = 100000000;
constexpr std::uint32_t kPclk = kCoreHz / 4;         ///< TIMER0/1, UART0, ADC
constexpr std::uint32_t kPwmPclk = kCoreHz;          ///< PWM1
constexpr std::uint32_t kPwmPeriod = kPwmPclk / 20000u;  ///< 5000 counts at 20 kHz
constexpr unsigned kDirPin0 = 4;                     ///< direction of joint i on P0.(4 + i)

RingBuffer<512> g_rx;
RingBuffer<1024> g_tx;
volatile std::uint32_t g_rx_overflows = 0;
volatile std::uint32_t g_ticks = 0;
hal::ResetCause g_reset = hal::ResetCause::unknown;
std::uint16_t g_injected[hal::kJoints] = {};
bool g_inject = false;
float g_duty[hal::kJoints] = {};

void pll0_feed() noexcept {
  reg(kPll0Feed) = 0xAA;
  reg(kPll0Feed) = 0x55;
}

void clock_init() noexcept {
  // Flash accelerator: 5 CPU clocks per flash access, required above 80 MHz (ch. 5, FLASHCFG).
  reg(kFlashCfg) = (reg(kFlashCfg) & 0x0FFFu) | (4u << 12);
  // Peripheral clocks must be chosen before PLL0 is connected (§4.7.3): PWM1 = CCLK, the rest CCLK / 4.
  reg(kPclkSel0) = 1u << kPclkSelPwm1Shift;
  // Main oscillator, 1-20 MHz range (§3.7.1), and wait until it is stable.
  reg(kScs) = 1u << 5;
  while ((reg(kScs) & (1u << 6)) == 0) {
  }
  // §4.5.13: disconnect and disable PLL0 (each with a feed), select the source, configure, enable, set the
  // CPU divider, wait for lock, connect.
  if ((reg(kPll0Stat) & (1u << 25)) != 0) {
    reg(kPll0Con) = 1u;
    pll0_feed();
  }
  reg(kPll0Con) = 0u;
  pll0_feed();
  reg(kClkSrcSel) = 1u;                 // main oscillator
  reg(kPll0Cfg) = (25u - 1u) | ((2u - 1u) << 16);  // M = 25, N = 2
  pll0_feed();
  reg(kPll0Con) = 1u;
  pll0_feed();
  reg(kCclkCfg) = 3u - 1u;              // CCLK = 300 MHz / 3
  while ((reg(kPll0Stat) & (1u << 26)) == 0) {
  }
  reg(kPll0Con) = 3u;
  pll0_feed();
  while ((reg(kPll0Stat) & ((1u << 24) | (1u << 25))) != ((1u << 24) | (1u << 25))) {
  }
}

void read_reset_cause() noexcept {
  const std::uint32_t r = reg(kRsid);
  if ((r & (1u << 2)) != 0)
    g_reset = hal::ResetCause::watchdog;
  else if ((r & (1u << 0)) != 0)
    g_reset = hal::ResetCause::power_on;
  else if ((r & (1u << 3)) != 0)
    g_reset = hal::ResetCause::brownout;
  else if ((r & (1u << 1)) != 0)
    g_reset = hal::ResetCause::external;
  else
    g_reset = hal::ResetCause::software;  // SYSRESETREQ sets none of the RSID bits
  reg(kRsid) = r & 0xFu;
  reg(kWdMod) = reg(kWdMod) & ~(1u << 2);  // clear WDTOF
}

void timer1_micros_init() noexcept {
  reg(kTimer1 + kTimTcr) = 2u;  // reset
  reg(kTimer1 + kTimCtcr) = 0u;
  reg(kTimer1 + kTimPr) = kPclk / 1000000u - 1u;  // 1 MHz
  reg(kTimer1 + kTimMcr) = 0u;
  reg(kTimer1 + kTimTcr) = 1u;
}

void dwt_init() noexcept {
  reg(core::kDemcr) = reg(core::kDemcr) | (1u << 24);  // TRCENA
  reg(core::kDwtCyccnt) = 0;
  reg(core::kDwtCtrl) = reg(core::kDwtCtrl) | 1u;     // CYCCNTENA
}

void uart0_init() noexcept {
  // P0.2 = TXD0, P0.3 = RXD0 (PINSEL0 bits 5:4 and 7:6 = 01).
  reg(kPinSel0) = (reg(kPinSel0) & ~(0xFu << 4)) | (0x5u << 4);
  // 115200 baud from PCLK = 25 MHz: 25e6 / (16 * 12 * (1 + 1/8)) = 115741 (+0.5 %) (§14.4, FDR).
  reg(kU0Lcr) = 0x83u;  // 8N1, DLAB = 1
  reg(kU0Rbr) = 12u;    // DLL
  reg(kU0Ier) = 0u;     // DLM
  reg(kU0Fdr) = (8u << 4) | 1u;  // MULVAL = 8, DIVADDVAL = 1
  reg(kU0Lcr) = 0x03u;  // DLAB = 0
  reg(kU0Iir) = 0x07u;  // FCR: FIFOs on and reset, receive trigger at 1 byte
  reg(kU0Ier) = 0x1u;   // receive data interrupt (THRE enabled while there is something to send)
  nvic_enable(kIrqUart0, 0x40);
}

void uart_fill_tx() noexcept {
  // THRE: the 16-byte transmit FIFO is empty; refill it (§14.4, LSR bit 5).
  std::uint8_t b;
  if ((reg(kU0Lsr) & (1u << 5)) != 0)
    for (int k = 0; k < 16 && g_tx.pop(b); ++k) reg(kU0Rbr) = b;
  // The THRE interrupt only while bytes wait in the ring (what is in the FIFO leaves by itself).
  reg(kU0Ier) = g_tx.size() > 0 ? 0x3u : 0x1u;
}

void adc_init() noexcept {
  // AD0.0-AD0.3 on P0.23-P0.26 (PINSEL1 function 01), AD0.4/AD0.5 on P1.30/P1.31 (PINSEL3 function 11);
  // no pull resistors on analog pins (PINMODE 10).
  reg(kPinSel1) = (reg(kPinSel1) & ~(0xFFu << 14)) | (0x55u << 14);
  reg(kPinMode1) = (reg(kPinMode1) & ~(0xFFu << 14)) | (0xAAu << 14);
  reg(kPinSel3) = (reg(kPinSel3) & ~(0xFu << 28)) | (0xFu << 28);
  reg(kPinMode3) = (reg(kPinMode3) & ~(0xFu << 28)) | (0xAu << 28);
  // SEL = channels 0-5, CLKDIV = 1 (25 MHz / 2 = 12.5 MHz <= 13 MHz), BURST, PDN; START = 000 in burst.
  reg(kAd0Cr) = 0x3Fu | (1u << 8) | (1u << 16) | (1u << 21);
}

void pwm_init() noexcept {
  // PWM1.1-PWM1.6 on P2.0-P2.5 (PINSEL4 function 01); direction pins P0.4-P0.9 as GPIO outputs, low.
  reg(kPinSel4) = (reg(kPinSel4) & ~0xFFFu) | 0x555u;
  reg(kPinSel0) = reg(kPinSel0) & ~(0xFFFu << (2 * kDirPin0));
  reg(kFio0Clr) = 0x3Fu << kDirPin0;
  reg(kFio0Dir) = reg(kFio0Dir) | (0x3Fu << kDirPin0);
  reg(kPwmTcr) = 2u;           // counter reset
  reg(kPwmPr) = 0u;
  reg(kPwmMr0) = kPwmPeriod;   // period
  for (std::uintptr_t mr : kPwmMr) reg(mr) = 0u;  // single edge: a match value of 0 keeps the output low
  reg(kPwmMcr) = 1u << 1;      // reset on MR0
  reg(kPwmLer) = 0x7Fu;
  reg(kPwmPcr) = 0x3Fu << 9;   // single-edge outputs 1-6 enabled
  reg(kPwmTcr) = 1u | (1u << 3);  // counter and PWM mode on
}

}  // namespace
}  // namespace ismc::board

using namespace ismc::board;

extern "C" void TIMER0_IRQHandler() noexcept {
  reg(kTimer0 + kTimIr) = 1u;  // MR0 flag
  g_ticks = g_ticks + 1;
}

extern "C" void UART0_IRQHandler() noexcept {
  // Drain the receiver (RDR, LSR bit 0), then serve the transmitter; IIR read acknowledges THRE.
  const std::uint32_t iir = reg(kU0Iir);
  (void)iir;
  while ((reg(kU0Lsr) & 1u) != 0) {
    const auto b = static_cast<std::uint8_t>(reg(kU0Rbr));
    if (!g_rx.push(b)) g_rx_overflows = g_rx_overflows + 1;
  }
  uart_fill_tx();
}

namespace ismc::hal {

namespace {
const BoardInfo kInfo{"lpc1768", 0, board::kCoreHz, board::kCoreHz, 1, 1, false, true, 4095};
}

void init() noexcept {
  irq_off();
  read_reset_cause();
  clock_init();
  // Power the peripherals in use (§4.8.9).
  reg(kPconp) = reg(kPconp) | kPconpTim0 | kPconpTim1 | kPconpUart0 | kPconpPwm1 | kPconpAdc | kPconpGpio;
  pwm_init();
  timer1_micros_init();
  dwt_init();
  adc_init();
  uart0_init();
  irq_on();
}

const BoardInfo& info() noexcept { return kInfo; }
ResetCause reset_cause() noexcept { return g_reset; }

std::uint32_t micros() noexcept { return reg(kTimer1 + kTimTc); }
std::uint32_t cost_now() noexcept { return reg(core::kDwtCyccnt); }

bool tick_start(std::uint32_t rate_hz) noexcept {
  if (rate_hz == 0 || rate_hz > 5000) return false;
  reg(kTimer0 + kTimTcr) = 2u;
  reg(kTimer0 + kTimCtcr) = 0u;
  reg(kTimer0 + kTimPr) = 0u;
  reg(kTimer0 + kTimMr0) = kPclk / rate_hz - 1u;
  reg(kTimer0 + kTimMcr) = 0x3u;  // interrupt and reset on MR0
  reg(kTimer0 + kTimIr) = 0x3Fu;
  g_ticks = 0;
  nvic_enable(kIrqTimer0, 0x20);
  reg(kTimer0 + kTimTcr) = 1u;
  return true;
}

void tick_stop() noexcept {
  reg(kTimer0 + kTimTcr) = 0u;
  nvic_disable(kIrqTimer0);
}

std::uint32_t tick_count() noexcept { return g_ticks; }

bool adc_read(std::uint16_t counts[kJoints]) noexcept {
  if (g_inject) {
    for (int i = 0; i < kJoints; ++i) counts[i] = g_injected[i];
    g_inject = false;
    return true;
  }
  bool fresh = true;
  for (int i = 0; i < kJoints; ++i) {
    const std::uint32_t dr = reg(kAd0Dr0 + 4u * static_cast<unsigned>(i));  // reading clears DONE
    fresh = fresh && (dr & (1u << 31)) != 0;
    counts[i] = static_cast<std::uint16_t>((dr >> 4) & 0xFFFu);
  }
  return fresh;
}

void adc_inject(const std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) g_injected[i] = counts[i];
  g_inject = true;
}

void pwm_write(const float duty[kJoints]) noexcept {
  std::uint32_t set = 0, clr = 0;
  for (int i = 0; i < kJoints; ++i) {
    float d = duty[i];
    bool clipped = false;
    d = !math::is_finite(d) ? 0.0f : math::clip_unit(d, clipped);  // from the bits, no soft-float compares
    g_duty[i] = d;
    const float a = d < 0.0f ? -d : d;
    // Single edge (§24.6): high from the period start until the match; 0 stays low, > MR0 stays high.
    const std::uint32_t mr = a >= 1.0f ? kPwmPeriod + 1u : static_cast<std::uint32_t>(a * float(kPwmPeriod) + 0.5f);
    reg(kPwmMr[i]) = mr;
    (d < 0.0f ? set : clr) |= 1u << (kDirPin0 + static_cast<unsigned>(i));
  }
  reg(kFio0Set) = set;
  reg(kFio0Clr) = clr;
  reg(kPwmLer) = 0x7Eu;  // latch MR1-MR6 at the next period
}

void pwm_off() noexcept {
  for (std::uintptr_t mr : kPwmMr) reg(mr) = 0u;
  reg(kPwmLer) = 0x7Eu;
  for (float& d : g_duty) d = 0.0f;
}

void pwm_read(float duty[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) duty[i] = g_duty[i];
}

std::size_t uart_read(std::uint8_t* dst, std::size_t cap) noexcept {
  // The main loop's use of a ring is a critical section (ring_buffer.hpp).
  irq_off();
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
  uart_fill_tx();
  irq_on();
  return ok;
}

std::uint32_t uart_rx_overflows() noexcept { return g_rx_overflows; }

void watchdog_start(std::uint32_t timeout_ms) noexcept {
  // IRC (4 MHz) through the fixed divide-by-4: one count per microsecond (§28.4).
  reg(kWdClkSel) = 0u;
  const std::uint32_t tc = timeout_ms * 1000u;
  reg(kWdTc) = tc < 0xFFu ? 0xFFu : tc;
  reg(kWdMod) = 0x3u;  // WDEN | WDRESET; runs from the first feed
  watchdog_feed();
}

void watchdog_feed() noexcept {
  // The two feed writes must not be split by another access to the WDT (§28.4, WDFEED).
  irq_off();
  reg(kWdFeed) = 0xAAu;
  reg(kWdFeed) = 0x55u;
  irq_on();
}

void debug_write(const char*) noexcept {}
bool selftest_requested() noexcept { return false; }

[[noreturn]] void exit(int) noexcept {
  pwm_off();
  board::system_reset();
}

// The real chip's main loop keeps polling: its UART needs no host-side servicing and power is not a concern.
void idle(std::uint32_t) noexcept {}

void irq_disable() noexcept { irq_off(); }
void irq_enable() noexcept { irq_on(); }

}  // namespace ismc::hal

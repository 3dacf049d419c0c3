#include "simavr_pil.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "quadlab/core/error.h"

extern "C" {
#include <avr_ioport.h>
#include <avr_twi.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
}

namespace quadlab::pil {
namespace {

constexpr double kCpuHz = 16e6;
constexpr std::uint8_t kMpuAddress = 0x68;
constexpr std::uint8_t kFirstRegister = 0x3B;  // ACCEL_XOUT_H; the snapshot covers 0x3B…0x48
constexpr double kSensorSamplePeriod_s = 1e-3;

// Everything the simulator's callbacks touch.
struct Bench {
  avr_t* avr = nullptr;
  const firmware::RigPlant* plant = nullptr;
  double max_step_s = 5e-4;
  // plant
  bool released = false;
  std::uint64_t t0_cycle = 0;
  double plant_t = 0.0;
  firmware::RigState x = firmware::RigState::Zero();
  firmware::EscCommand u = firmware::EscCommand::Zero();
  // sensor
  bool selected = false;
  bool expect_pointer = false;
  std::uint8_t pointer = 0;
  std::array<std::uint8_t, 14> regs{};
  double snapshot_t = -1.0;
  bool have_snapshot = false;
  std::uint64_t last_busy_rise = 0;
  double delay_sum = 0.0;
  int delay_count = 0;
  std::vector<double> sample_angle_deg;
  // pins
  std::uint64_t d8_rise = 0, d9_rise = 0, d3_rise = 0, d5_rise = 0;
  bool d8 = false, d9 = false, d3 = false, d5 = false;
  std::uint64_t prev_busy_rise = 0;
  PilResult* out = nullptr;

  double now_s() const { return static_cast<double>(avr->cycle - t0_cycle) / kCpuHz; }
  void sync() {
    if (!released) return;
    const double t = now_s();
    firmware::advance(*plant, x, u, t - plant_t, max_step_s);
    plant_t = t;
  }
};

void on_twi(avr_irq_t*, uint32_t value, void* param) {
  auto& b = *static_cast<Bench*>(param);
  avr_twi_msg_irq_t v;
  v.u.v = value;
  avr_irq_t* reply = avr_io_getirq(b.avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
  if (v.u.twi.msg & TWI_COND_STOP) b.selected = false;
  if (v.u.twi.msg & TWI_COND_START) {
    b.selected = (v.u.twi.addr >> 1) == kMpuAddress;
    b.expect_pointer = b.selected && !(v.u.twi.addr & 1);
    if (b.selected) avr_raise_irq(reply, avr_twi_irq_msg(TWI_COND_ACK, v.u.twi.addr, 1));
  }
  if (!b.selected) return;
  if (v.u.twi.msg & TWI_COND_WRITE) {
    avr_raise_irq(reply, avr_twi_irq_msg(TWI_COND_ACK, v.u.twi.addr, 1));
    if (b.expect_pointer) {
      b.expect_pointer = false;
      b.pointer = v.u.twi.data;
      b.sync();
      const double t = b.released ? b.now_s() : -1.0;
      if (!b.have_snapshot || !b.released || t - b.snapshot_t >= kSensorSamplePeriod_s - 1e-12) {
        b.regs = firmware::sensor_registers(firmware::sensor_sample(b.x));
        b.snapshot_t = t;
        b.have_snapshot = true;
        if (b.released && b.pointer == kFirstRegister) {
          b.sample_angle_deg.push_back(b.x[0] * 180.0 / std::numbers::pi);
          b.delay_sum += static_cast<double>(b.avr->cycle - b.last_busy_rise) / kCpuHz;
          ++b.delay_count;
        }
      }
    } else {
      ++b.pointer;  // register writes (PWR_MGMT_1 ← 0) are accepted and have no effect here
    }
  }
  if (v.u.twi.msg & TWI_COND_READ) {
    const int i = b.pointer - kFirstRegister;
    const std::uint8_t data = (i >= 0 && i < 14) ? b.regs[static_cast<std::size_t>(i)] : 0;
    ++b.pointer;
    avr_raise_irq(reply, avr_twi_irq_msg(TWI_COND_READ, v.u.twi.addr, data));
  }
}

void on_uart(avr_irq_t*, uint32_t value, void* param) {
  static_cast<Bench*>(param)->out->serial_log.push_back(static_cast<char>(value & 0xFF));
}

// D8: control step timing.
void on_d8(avr_irq_t*, uint32_t value, void* param) {
  auto& b = *static_cast<Bench*>(param);
  const bool level = value != 0;
  if (level == b.d8) return;
  b.d8 = level;
  if (level) {
    b.d8_rise = b.avr->cycle;
  } else if (b.released) {
    b.out->step_cycles.push_back(b.avr->cycle - b.d8_rise);
  }
}

// D9: busy time, loop period; its first rise releases the plant.
void on_d9(avr_irq_t*, uint32_t value, void* param) {
  auto& b = *static_cast<Bench*>(param);
  const bool level = value != 0;
  if (level == b.d9) return;
  b.d9 = level;
  if (level) {
    if (!b.released) {
      b.released = true;
      b.x = b.plant->rest_state(b.u);
      b.t0_cycle = b.avr->cycle;
      b.plant_t = 0.0;
      b.have_snapshot = false;
    } else {
      b.out->period_s.push_back(static_cast<double>(b.avr->cycle - b.d9_rise) / kCpuHz);
    }
    b.d9_rise = b.avr->cycle;
    b.last_busy_rise = b.avr->cycle;
  } else if (b.released) {
    b.out->busy_cycles.push_back(b.avr->cycle - b.d9_rise);
  }
}

template <int kMotor>
void on_esc(avr_irq_t*, uint32_t value, void* param) {
  auto& b = *static_cast<Bench*>(param);
  const bool level = value != 0;
  bool& state = kMotor == 0 ? b.d3 : b.d5;
  std::uint64_t& rise = kMotor == 0 ? b.d3_rise : b.d5_rise;
  if (level == state) return;
  state = level;
  if (level) {
    rise = b.avr->cycle;
    return;
  }
  if (!b.released || rise < b.t0_cycle) return;
  // The ESC reads the width with a 0.5 µs timer: round to whole Timer1 ticks (8 cycles).
  const double ticks = std::round(static_cast<double>(b.avr->cycle - rise) / 8.0);
  const double width_us = ticks / firmware::TimingPlan::kTicksPerUs;
  b.sync();
  b.u[kMotor] = width_us;
  (kMotor == 0 ? b.out->pulse4_us : b.out->pulse2_us).push_back(width_us);
}

// simavr's messages go to stderr, and only errors: stdout carries the command's JSON.
void quiet_logger(avr_t*, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) return;
  std::vfprintf(stderr, format, ap);
}

// simavr 1.6's avr_terminate frees the core's flash, RAM and I/O but not the core itself, which
// avr_make_mcu_by_name allocated with one malloc (avr_core_allocate); the IRQ tables it keeps
// internally are not reachable from its API (docs/robustness.md, LeakSanitizer suppressions).
struct AvrDeleter {
  void operator()(avr_t* a) const {
    if (a) {
      avr_terminate(a);
      std::free(a);
    }
  }
};

// elf_read_firmware mallocs the image, EEPROM, fuse and lock sections and one block per symbol;
// the caller owns them. Destroyed after the core (declared before it), which may point at the
// symbols while it runs.
struct FirmwareDeleter {
  void operator()(elf_firmware_t* fw) const {
    if (!fw) return;
    std::free(fw->flash);
    std::free(fw->eeprom);
    std::free(fw->fuse);
    std::free(fw->lockbits);
#if ELF_SYMBOLS
    for (std::uint32_t i = 0; i < fw->symbolcount; ++i) std::free(fw->symbol[i]);
    std::free(fw->symbol);
#endif
    delete fw;
  }
};

}  // namespace

firmware::LoopResponse parse_log(const std::string& log) {
  firmware::LoopResponse r;
  std::istringstream in(log);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    double v[6];
    int fields = 0;
    std::size_t pos = 0;
    while (fields < 6) {
      const std::size_t tab = line.find('\t', pos);
      const std::string cell = line.substr(pos, tab == std::string::npos ? std::string::npos : tab - pos);
      char* end = nullptr;
      v[fields] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v[fields])) {
        throw InputError(fmt::format("serial log line {}: field {} '{}' is not a number", n,
                                     fields + 1, cell));
      }
      ++fields;
      if (tab == std::string::npos) break;
      pos = tab + 1;
      if (fields == 6) {
        throw InputError(fmt::format("serial log line {}: more than 6 tab-separated fields", n));
      }
    }
    if (fields != 6) {
      throw InputError(fmt::format("serial log line {}: expected 6 tab-separated fields, got {}", n,
                                   fields));
    }
    r.time_s.push_back(v[0]);
    r.reference_deg.push_back(v[1]);
    r.pwm4_us.push_back(v[2]);
    r.pwm2_us.push_back(v[3]);
    r.rate_deg_s.push_back(v[4]);
    r.angle_est_deg.push_back(v[5]);
  }
  return r;
}

PilResult run_pil(const std::string& elf_path, const firmware::FirmwareDesign& design,
                  const firmware::RigPlant& plant, const PilOptions& options) {
  const firmware::TimingPlan plan = firmware::plan_timing(design);
  if (!std::filesystem::is_regular_file(elf_path)) {
    throw InputError(fmt::format("{}: the firmware ELF does not exist (build it with `make firmware`)",
                                 elf_path));
  }
  if (!(options.duration_s > 0.0) || !(options.max_step_s > 0.0)) {
    throw InputError("pil: the duration and the plant step must be positive");
  }
  avr_global_logger_set(quiet_logger);
  std::unique_ptr<elf_firmware_t, FirmwareDeleter> fw(new elf_firmware_t);
  std::memset(fw.get(), 0, sizeof(elf_firmware_t));
  if (elf_read_firmware(elf_path.c_str(), fw.get()) != 0 || fw->flashsize == 0) {
    throw InputError(fmt::format("{}: not a readable AVR ELF file", elf_path));
  }
  PilResult result;
  result.flash_bytes = fw->flashsize;
  result.ram_bytes = static_cast<std::uint64_t>(fw->datasize) + fw->bsssize;
  std::unique_ptr<avr_t, AvrDeleter> avr(avr_make_mcu_by_name("atmega328p"));
  if (!avr) throw NumericalError("pil: simavr has no atmega328p model");
  avr_init(avr.get());
  avr->log = LOG_ERROR;
  avr->frequency = static_cast<std::uint32_t>(kCpuHz);
  avr_load_firmware(avr.get(), fw.get());
  avr->frequency = static_cast<std::uint32_t>(kCpuHz);

  Bench b;
  b.avr = avr.get();
  b.plant = &plant;
  b.max_step_s = options.max_step_s;
  b.u = design.base_us;
  b.out = &result;

  std::uint32_t flags = 0;
  avr_ioctl(avr.get(), AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_STDIO);
  avr_ioctl(avr.get(), AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(avr.get(), AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          on_uart, &b);
  avr_irq_register_notify(avr_io_getirq(avr.get(), AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT),
                          on_twi, &b);
  avr_irq_register_notify(avr_io_getirq(avr.get(), AVR_IOCTL_IOPORT_GETIRQ('B'), 0), on_d8, &b);
  avr_irq_register_notify(avr_io_getirq(avr.get(), AVR_IOCTL_IOPORT_GETIRQ('B'), 1), on_d9, &b);
  avr_irq_register_notify(avr_io_getirq(avr.get(), AVR_IOCTL_IOPORT_GETIRQ('D'), 3), on_esc<0>, &b);
  avr_irq_register_notify(avr_io_getirq(avr.get(), AVR_IOCTL_IOPORT_GETIRQ('D'), 5), on_esc<1>, &b);

  // Setup + arming + the requested time + a margin of half a period for the last log line.
  const double total_s = 0.5 + design.arm_time_s + options.duration_s + 0.5 * design.sample_time_s;
  const auto limit = static_cast<std::uint64_t>(total_s * kCpuHz);
  const auto wall0 = std::chrono::steady_clock::now();
  while (avr->cycle < limit) {
    const int state = avr_run(avr.get());
    if (state == cpu_Done || state == cpu_Crashed) break;
  }
  result.cycles_run = avr->cycle;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  (void)plan;

  if (!b.released || result.step_cycles.empty()) {
    throw InputError(fmt::format(
        "{}: the firmware ran {:.2f} s without a control step (is it the quadlab rig firmware for "
        "this design?)",
        elf_path, static_cast<double>(result.cycles_run) / kCpuHz));
  }
  // Cut the log to whole lines, then parse.
  const std::size_t last_newline = result.serial_log.rfind('\n');
  const std::string whole = last_newline == std::string::npos ? std::string()
                                                               : result.serial_log.substr(0, last_newline + 1);
  result.response = parse_log(whole);
  if (result.response.size() == 0) {
    throw InputError(fmt::format("{}: the firmware printed no log lines", elf_path));
  }
  const std::size_t n = std::min(result.response.size(), b.sample_angle_deg.size());
  result.response.angle_deg.assign(b.sample_angle_deg.begin(), b.sample_angle_deg.begin() + static_cast<long>(n));
  auto trim = [n](std::vector<double>& v) { if (v.size() > n) v.resize(n); };
  trim(result.response.time_s);
  trim(result.response.reference_deg);
  trim(result.response.pwm4_us);
  trim(result.response.pwm2_us);
  trim(result.response.rate_deg_s);
  trim(result.response.angle_est_deg);
  result.sensor_delay_s = b.delay_count ? b.delay_sum / b.delay_count : 0.0;
  return result;
}

}  // namespace quadlab::pil

"""Bare-metal support files of the processor-in-the-loop build (``make pil`` in generated/c): QEMU ``mps2-an386``
(Cortex-M4F) startup code, linker script and semihosting glue, emitted verbatim (after the banner) by
:func:`sfjm_codegen.c_emit.render_support`.  Kept as Python strings so that they ship in the wheel with the
emitter (``sfjm codegen`` from an installed copy writes the same files).
"""

from __future__ import annotations

__all__ = ["PIL_FILES"]

PIL_STARTUP_AN386_S = r"""/* Vector table + reset handler for the Cortex-M4F of QEMU's mps2-an386
 * (bare metal, newlib + semihosting).
 * Reset: enable the FPU (CPACR CP10/CP11 full access), copy .data from its load address, zero .bss,
 * run the C runtime constructors, fetch argc/argv through semihosting, call main, exit(main's value). */
    .syntax unified
    .cpu cortex-m4
    .fpu fpv4-sp-d16
    .thumb

    .section .isr_vector, "a", %progbits
    .align 2
    .global __isr_vector
__isr_vector:
    .word __stack_top          /* 0: initial SP */
    .word Reset_Handler        /* 1: reset */
    .word Fault_Handler        /* 2: NMI */
    .word Fault_Handler        /* 3: HardFault */
    .word Fault_Handler        /* 4: MemManage */
    .word Fault_Handler        /* 5: BusFault */
    .word Fault_Handler        /* 6: UsageFault */
    .word 0, 0, 0, 0           /* 7-10: reserved */
    .word Fault_Handler        /* 11: SVCall */
    .word Fault_Handler        /* 12: DebugMonitor */
    .word 0                    /* 13: reserved */
    .word Fault_Handler        /* 14: PendSV */
    .word Fault_Handler        /* 15: SysTick (never enabled as an interrupt here) */
    .rept 32                   /* external interrupts 0..31: unused */
    .word Fault_Handler
    .endr

    .text
    .thumb_func
    .global Reset_Handler
    .type Reset_Handler, %function
Reset_Handler:
    /* FPU on before any floating-point instruction: CPACR (0xE000ED88) |= 0xF << 20 */
    ldr   r0, =0xE000ED88
    ldr   r1, [r0]
    orr   r1, r1, #(0xF << 20)
    str   r1, [r0]
    dsb
    isb
    /* .data: copy [_sidata ..) to [_sdata, _edata) */
    ldr   r0, =_sidata
    ldr   r1, =_sdata
    ldr   r2, =_edata
1:  cmp   r1, r2
    bhs   2f
    ldr   r3, [r0], #4
    str   r3, [r1], #4
    b     1b
2:  /* .bss: zero [_sbss, _ebss) */
    ldr   r1, =_sbss
    ldr   r2, =_ebss
    movs  r3, #0
3:  cmp   r1, r2
    bhs   4f
    str   r3, [r1], #4
    b     3b
4:  bl    __libc_init_array
    bl    initialise_monitor_handles   /* newlib/librdimon: stdin/stdout/stderr over semihosting */
    bl    pil_startup_main             /* pil_sys.c: argc/argv from SYS_GET_CMDLINE, exit(main(...)) */
5:  b     5b
    .size Reset_Handler, . - Reset_Handler

    .thumb_func
    .weak Fault_Handler
    .type Fault_Handler, %function
Fault_Handler:
    /* report the exception number, then exit(128 + IPSR) through semihosting */
    mrs   r0, ipsr
    bl    pil_fault
6:  b     6b
    .size Fault_Handler, . - Fault_Handler

    .ltorg
"""

PIL_AN386_LD = r"""/* Linker script for QEMU mps2-an386 (Cortex-M4F), checked with QEMU 7.2 "info mtree":
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1 (4 MiB)   -- code ("flash"); the vector table sits at 0 (VTOR reset value)
 *   0x01000000 .. 0x01003fff  block RAM (16 KiB)   -- unused
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2&3 (4 MiB) -- data, bss, heap, stack
 *   0x21000000 .. 0x21ffffff  PSRAM (16 MiB)       -- unused
 */
ENTRY(Reset_Handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 0x10000;   /* 64 KiB main stack */

SECTIONS
{
  .text :
  {
    KEEP(*(.isr_vector))
    *(.text .text.* .gnu.linkonce.t.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > CODE

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > CODE
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > CODE
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > CODE

  . = ALIGN(4);
  _sidata = .;                       /* load address of .data (in CODE) */

  .data : AT(_sidata)
  {
    _sdata = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM

  .bss (NOLOAD) :
  {
    _sbss = .;
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
    __bss_end__ = .;
  } > RAM

  /* heap: from end of .bss up to the stack (newlib _sbrk grows from "end") */
  . = ALIGN(8);
  end = .;
  __end__ = .;
  PROVIDE(_end = .);

  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __stack_top - STACK_SIZE;
  __heap_limit = __stack_limit;
  ASSERT(end <= __stack_limit, "RAM overflow: data + bss run into the stack")
}
"""

PIL_SYS_C = r"""/* Bare-metal glue for the PIL firmware on QEMU mps2-an386: semihosting command line -> argc/argv,
 * fault reporting, and a SysTick free-running counter for instruction counting under -icount. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "pil_sys.h"

#define SH_SYS_WRITE0 0x04u
#define SH_SYS_GET_CMDLINE 0x15u
#define SH_SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t semihost(uint32_t op, void *param) {
  register uint32_t r0 __asm__("r0") = op;
  register void *r1 __asm__("r1") = param;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void pil_puts_raw(const char *s) { semihost(SH_SYS_WRITE0, (void *)s); }

/* exit without the C library (used from the fault handler) */
void pil_exit_raw(int code) {
  uint32_t blk[2];
  blk[0] = ADP_STOPPED_APPLICATION_EXIT;
  blk[1] = (uint32_t)code;
  semihost(SH_SYS_EXIT_EXTENDED, blk);
  for (;;) {
  }
}

void pil_fault(uint32_t ipsr) {
  static const char hex[] = "0123456789abcdef";
  char msg[] = "PIL FAULT: exception 0x??\n";
  msg[23] = hex[(ipsr >> 4) & 0xfu];
  msg[24] = hex[ipsr & 0xfu];
  pil_puts_raw(msg);
  pil_exit_raw(128 + (int)(ipsr & 0xffu));
}

int main(int argc, char **argv);

#define PIL_MAX_ARGS 16
void pil_startup_main(void) {
  static char cmdline[512];
  static char *argv[PIL_MAX_ARGS + 1];
  uint32_t blk[2];
  int argc = 0;
  char *p;
  blk[0] = (uint32_t)(uintptr_t)cmdline;
  blk[1] = sizeof(cmdline);
  if (semihost(SH_SYS_GET_CMDLINE, blk) == 0u) {
    cmdline[sizeof(cmdline) - 1u] = '\0';
    p = cmdline;
    while (*p != '\0' && argc < PIL_MAX_ARGS) {
      while (*p == ' ') *p++ = '\0';
      if (*p == '\0') break;
      argv[argc++] = p;
      while (*p != '\0' && *p != ' ') ++p;
    }
  }
  if (argc == 0) argv[argc++] = "pil";
  argv[argc] = 0;
  exit(main(argc, argv));
}

/* SysTick as a free-running 24-bit down counter on the processor clock (CLKSOURCE = 1). */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
void pil_timer_start(void) {
  SYST_CSR = 0u;
  SYST_RVR = 0x00FFFFFFu;
  SYST_CVR = 0u; /* any write clears the counter; it reloads on the next tick */
  SYST_CSR = 0x5u; /* ENABLE | CLKSOURCE(processor clock), no interrupt */
}
uint32_t pil_timer_now(void) { return SYST_CVR; }

/* -nostartfiles drops crti/crtn: __libc_init_array / __libc_fini_array still call these */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}
"""

PIL_SYS_H = r"""#ifndef PIL_SYS_H
#define PIL_SYS_H
#include <stdint.h>
void pil_puts_raw(const char *s);
void pil_exit_raw(int code);
void pil_fault(uint32_t ipsr);
void pil_startup_main(void);
void pil_timer_start(void);
uint32_t pil_timer_now(void);
/* inline read of SysTick CVR for timed regions (a single volatile load) */
static inline uint32_t pil_now(void) { return *(volatile uint32_t *)0xE000E018u; }
/* ticks elapsed between two pil_timer_now() readings (down counter, 24 bits) */
static inline uint32_t pil_ticks(uint32_t start, uint32_t end) { return (start - end) & 0x00FFFFFFu; }
#endif
"""

#: file name in generated/c -> text (without the banner)
PIL_FILES: dict[str, str] = {
    "pil_startup_an386.s": PIL_STARTUP_AN386_S,
    "pil_an386.ld": PIL_AN386_LD,
    "pil_sys.c": PIL_SYS_C,
    "pil_sys.h": PIL_SYS_H,
}

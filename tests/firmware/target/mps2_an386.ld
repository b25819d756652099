/* Memory map of the MPS2 AN386 (Cortex-M4) as QEMU models it: ZBT SSRAM1,
 * 4 MiB at 0x00000000 (code, vector table at 0), SSRAM2/3, 4 MiB at
 * 0x20000000 (data, stack at the top). RAM only: QEMU loads the ELF. */
MEMORY
{
  SSRAM1  (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
  SSRAM23 (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
SECTIONS
{
  .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) } > SSRAM1
  .ARM.exidx : { *(.ARM.exidx*) } > SSRAM1
  .data : { *(.data*) } > SSRAM23
  .bss (NOLOAD) : { __bss_start__ = .; *(.bss*) *(COMMON) . = ALIGN(4); __bss_end__ = .; } > SSRAM23
  __stack_top__ = ORIGIN(SSRAM23) + LENGTH(SSRAM23);
}

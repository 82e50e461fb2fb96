/* QEMU virt (RV32IMAC, no FPU): its DRAM at 0x8000_0000, where QEMU loads the ELF (-bios none).
   Split and sized like the Cortex-M4F build's memory.x (1 MiB as flash for code and tables,
   128 KiB of RAM), so that the two targets' sizes compare and what fits one fits the other. */
MEMORY
{
  FLASH : ORIGIN = 0x80000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x80100000, LENGTH = 128K
}

REGION_ALIAS("REGION_TEXT", FLASH);
REGION_ALIAS("REGION_RODATA", FLASH);
REGION_ALIAS("REGION_DATA", RAM);
REGION_ALIAS("REGION_BSS", RAM);
REGION_ALIAS("REGION_HEAP", RAM);
REGION_ALIAS("REGION_STACK", RAM);

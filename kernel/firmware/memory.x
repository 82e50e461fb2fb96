/* QEMU mps2-an386 (Cortex-M4F): SSRAM1 at 0x0 as flash, SSRAM2/3 at 0x2000_0000 as RAM;
   sized like an STM32F4 so that what fits here fits a typical station controller. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}

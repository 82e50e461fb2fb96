/* QEMU mps2-an386 (Cortex-M4F): SSRAM1 at 0x0 as flash, SSRAM2/3 at 0x2000_0000 as RAM;
   sized like an STM32F407 (1 MiB flash, 128 KiB of its RAM contiguous) so that what fits here
   fits a typical station controller. A scene's firmware uses a small part of the flash (the
   firmware table of the README); the link-time panic checks, which link every entry point of
   the kernel, use about 640 KB in f32 and f64, 860 KB for the finite-volume step in fixed
   point. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}

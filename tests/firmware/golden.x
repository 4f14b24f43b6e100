/* Arm MPS2 FPGA image AN386 (Cortex-M4) as emulated by qemu's `-machine mps2-an386`:
   4 MiB SSRAM1 at 0x0 holds the code and the vector table, 4 MiB SSRAM2/3 at
   0x20000000 the data, bss and the stack (16 MiB more PSRAM at 0x21000000 is unused). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The board budget of `src/bin/board.rs`: 256 KB of SRAM in one block at 0x20000000
   (the nRF52840's 256 KB, or the STM32F412's) and 1 MB of flash. The stack sits at the
   bottom of the SRAM, flip-link's layout: it grows down towards 0x20000000, below which
   the AN386 has no memory, so an overflow faults (and the run fails) instead of writing
   over the arenas. STACK + RAM = 256 KB is all the program may use; the linker refuses
   statics beyond RAM ("region `RAM' overflowed"). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1M
  STACK : ORIGIN = 0x20000000, LENGTH = 16K
  RAM   : ORIGIN = 0x20004000, LENGTH = 240K
}
_stack_start = ORIGIN(STACK) + LENGTH(STACK);
_stack_end = ORIGIN(STACK);

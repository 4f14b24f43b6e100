/* qemu's `virt` RISC-V board: 128 MiB of RAM at 0x80000000 by default (its flash at
   0x20000000 is not loaded by `-kernel`), so code, data, bss and the stack all live in
   RAM; the golden cases' arenas take under 2 MB of it. */
MEMORY
{
  RAM : ORIGIN = 0x80000000, LENGTH = 16M
}
REGION_ALIAS("REGION_TEXT", RAM);
REGION_ALIAS("REGION_RODATA", RAM);
REGION_ALIAS("REGION_DATA", RAM);
REGION_ALIAS("REGION_BSS", RAM);
REGION_ALIAS("REGION_HEAP", RAM);
REGION_ALIAS("REGION_STACK", RAM);

/* Linker script for the Arm MPS2 AN386 image (Cortex-M4F), as QEMU's
 * `-M mps2-an386` models it (`info mtree`): ZBT SSRAM1, 4 MB at 0x00000000,
 * holds the code and the vector table; ZBT SSRAM2/3, 4 MB at 0x20000000,
 * holds .data, .bss, the heap and the stack. For a real board change the two
 * MEMORY lines (e.g. FLASH 0x08000000 / RAM 0x20000000 on an STM32F4) and the
 * stack size; the rest is the same. Symbols used by startup.c and syscalls.c:
 * __data_load, __data_start/__data_end, __bss_start/__bss_end, __heap_start,
 * __stack_limit, __stack_top. */

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = 64K;

ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))          /* must come first: the core reads SP and PC from here */
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    /* Unwind tables (libgcc's soft-float helpers may carry them). */
    .ARM.exidx : { *(.ARM.exidx .ARM.exidx.* .gnu.linkonce.armexidx.*) } > FLASH

    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    /* Heap from the end of .bss up to the stack; stack at the top of RAM. */
    __heap_start = ALIGN(__bss_end, 8);
    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
    __stack_limit = __stack_top - STACK_SIZE;
    ASSERT(__heap_start <= __stack_limit, "RAM overflow: .data + .bss + stack do not fit")
}

/* LeakSanitizer's tracer must survive a dynamic TLS block that starts 16 bytes into a page
 * (docs/reliability.md, Sanitizers). GCC 12's runtime, when it intercepts __tls_get_addr, takes
 * such a block for one of glibc 2.19 and older, which put a header of two words (start, size)
 * before it: it reads the allocator's chunk header there as that range, and the leak check at exit
 * scans it and dies ("Tracer caught signal 11"). In a real process that happens by chance, where
 * malloc happens to put a library's block; here it is made to happen. ASan's allocator gives a
 * block of 33 to 48 bytes a 16-byte chunk header and no more, and hands out the chunks of a size
 * class one after the other: this program takes blocks of dynamic_tls_block.c's size until the
 * next one starts 16 bytes into a page, and then lets glibc allocate the library's block.
 * scripts/sanitize.sh sets intercept_tls_get_addr=0; then the block is an ordinary heap block,
 * and the one that only it points to is no leak either.
 *
 * Usage: dynamic_tls_at_page_offset_16 <path of the library>. Exit 0: the check at exit passed;
 * 77: the block did not land 16 bytes into a page here (another C library or runtime), so this
 * process proves nothing, and ctest reports a skip. */
#include <dlfcn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv)
{
    if (argc != 2)
    {
        fprintf(stderr, "usage: %s <dynamic_tls_block library>\n", argv[0]);
        return 2;
    }
    void* library = dlopen(argv[1], RTLD_NOW);
    if (!library)
    {
        fprintf(stderr, "cannot open %s: %s\n", argv[1], dlerror());
        return 2;
    }
    void* (*touch)(void) = (void* (*)(void))dlsym(library, "dynamic_tls_touch");
    if (!touch)
    {
        fprintf(stderr, "%s has no dynamic_tls_touch\n", argv[1]);
        return 2;
    }
    /* Blocks of the size of the library's (40 bytes), kept until the end: the chunk after the
     * last one starts 16 bytes into a page. */
    enum
    {
        most = 4096
    };
    static void* taken[most];
    int count = 0;
    taken[count++] = malloc(40);
    taken[count++] = malloc(40);
    const uintptr_t stride = (uintptr_t)taken[1] - (uintptr_t)taken[0];
    while (count < most && ((uintptr_t)taken[count - 1] + stride) % 4096 != 16)
        taken[count++] = malloc(40);
    const uintptr_t block = (uintptr_t)touch();
    for (int i = 0; i < count; ++i)
        free(taken[i]);
    if (block % 4096 != 16)
    {
        printf("the thread-local block is at %#lx, %lu bytes into its page, not 16: nothing to "
               "check here\n",
               (unsigned long)block, (unsigned long)(block % 4096));
        return 77;
    }
    printf("the thread-local block is at %#lx, 16 bytes into its page\n", (unsigned long)block);
    return 0; /* the leak check runs at exit */
}

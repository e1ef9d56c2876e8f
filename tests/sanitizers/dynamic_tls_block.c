/* The library of tests/sanitizers/dynamic_tls_at_page_offset_16.c: 40 bytes of thread-local
 * storage, which glibc allocates with malloc, per thread, the first time a thread uses them (a
 * dlopen'ed library's TLS is dynamic). */
#include <stdlib.h>

/* The first variable of the block: its address is the block's. */
__thread void* dynamic_tls_kept;
__thread char dynamic_tls_rest[32];

/* Uses the block and keeps a heap block that only the thread-local pointer refers to; returns
 * the thread-local block's address. */
void* dynamic_tls_touch(void)
{
    dynamic_tls_kept = malloc(100);
    dynamic_tls_rest[0] = 1;
    return &dynamic_tls_kept;
}

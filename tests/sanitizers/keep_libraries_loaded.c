/* Preloaded (LD_PRELOAD) into the tests that draw with OpenGL, in the sanitizer build only
 * (tests/CMakeLists.txt, docs/reliability.md): dlclose does nothing, so every library stays
 * mapped until the process exits.
 *
 * Why: LeakSanitizer looks for leaks at exit, scanning the globals of the libraries still
 * loaded. Mesa's GL driver (swrast_dri.so, loaded by libGLX_mesa through dlopen) keeps blocks
 * it allocates while drawing in its own globals and is unloaded with dlclose when the X display
 * closes, so at exit nothing points at those blocks any more and they are reported as leaks, with
 * return addresses into a library that is no longer there (unsymbolizable, so no suppression can
 * name them). With the driver kept loaded they are reachable and nothing is reported; a real leak
 * of ours is still reported, with its stack. */
#include <dlfcn.h>

int dlclose(void* handle)
{
    (void)handle;
    return 0;
}

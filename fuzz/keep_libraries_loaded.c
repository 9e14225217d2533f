/* Preloaded (LD_PRELOAD) by the sanitized test runs of ./vsgrasp test --sanitize, never part of
 * a product build: dlclose() keeps every library loaded, so that LeakSanitizer, which reports
 * leaks at exit, can still name the frames of memory a library allocated before it was
 * unloaded (Mesa's swrast_dri.so is unloaded by eglTerminate; its leaks would show as
 * "<unknown module>" and no suppression could match them). fuzz/lsan.supp then suppresses
 * them by the library's name. */
#include <dlfcn.h>

int dlclose(void* handle) {
  (void)handle;
  return 0;
}

/* Loads plugin.so (argv[1]) with dlopen and runs its refine loop. */
#include <dlfcn.h>
#include <stdio.h>

int main(int argc, char **argv) {
    if (argc < 2) return 2;
    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (h == NULL) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    /* POSIX's way from dlsym's void * to a function pointer (ISO C has none). */
    int (*run)(void);
    unsigned (*version)(void);
    *(void **)&run = dlsym(h, "plugin_run");
    *(void **)&version = dlsym(h, "lepp_version");
    if (run == NULL || version == NULL) {
        fprintf(stderr, "dlsym: %s\n", dlerror());
        return 1;
    }
    int failed = run();
    printf("plugin-host: lepp_version() = %u\n", version());
    return failed ? 1 : 0;
}

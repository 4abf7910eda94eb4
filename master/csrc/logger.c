/* The FMI 2.0 logger callback (a C variadic function) and memory callbacks for the master.
 * The message is formatted with vsnprintf and forwarded to a Rust sink, so that foreign FMUs that
 * pass real printf formats ("%d", "%g", ...) are logged correctly. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void master_log_sink(void *env, const char *instance, int status, const char *category,
                     const char *message);

void master_fmi2_logger(void *env, const char *instance, int status, const char *category,
                        const char *format, ...) {
    char small[1024];
    va_list args;
    if (format == NULL) {
        master_log_sink(env, instance, status, category, "(null message)");
        return;
    }
    va_start(args, format);
    int n = vsnprintf(small, sizeof small, format, args);
    va_end(args);
    if (n < 0) {
        master_log_sink(env, instance, status, category, format);
    } else if ((size_t)n < sizeof small) {
        master_log_sink(env, instance, status, category, small);
    } else {
        char *big = (char *)malloc((size_t)n + 1);
        if (big == NULL) {
            master_log_sink(env, instance, status, category, small);
            return;
        }
        va_start(args, format);
        vsnprintf(big, (size_t)n + 1, format, args);
        va_end(args);
        master_log_sink(env, instance, status, category, big);
        free(big);
    }
}

void *master_fmi2_calloc(size_t count, size_t size) { return calloc(count, size); }

void master_fmi2_free(void *pointer) { free(pointer); }

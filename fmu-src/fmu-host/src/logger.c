/*
 * The FMI 2.0 logger callback of fmu-host.
 *
 * fmi2CallbackLogger is printf-style and variadic:
 *     void logger(fmi2ComponentEnvironment, fmi2String instanceName, fmi2Status status,
 *                 fmi2String category, fmi2String message, ...);
 * Stable Rust can call and declare variadic C functions but cannot define one, so this file
 * formats the message with vsnprintf and hands the finished text to a non-variadic Rust
 * callback. There is no global state: the componentEnvironment the importer passed to
 * fmi2Instantiate points to a struct whose first member is that callback, so every
 * instance logs into its own sink.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* `format` is the FMU's format string as passed (NULL if it passed NULL); `message` the text
 * it formats to, or NULL if vsnprintf failed. */
typedef void (*fmu_host_sink_fn)(void *environment, const char *instance_name, int status,
                                  const char *category, const char *format, const char *message);

/* The first member of the Rust `LogSink` (#[repr(C)]). */
typedef struct {
    fmu_host_sink_fn sink;
} fmu_host_sink_header;

void fmu_host_logger(void *environment, const char *instance_name, int status,
                      const char *category, const char *message, ...)
{
    if (environment == NULL) {
        /* An importer that passes no environment gets no capture; nothing to do. */
        return;
    }
    fmu_host_sink_fn sink = ((const fmu_host_sink_header *)environment)->sink;
    if (message == NULL) {
        sink(environment, instance_name, status, category, NULL, NULL);
        return;
    }
    char small[1024];
    va_list arguments;
    va_start(arguments, message);
    va_list again;
    va_copy(again, arguments);
    int length = vsnprintf(small, sizeof small, message, arguments);
    va_end(arguments);
    if (length < 0) {
        va_end(again);
        sink(environment, instance_name, status, category, message, NULL);
        return;
    }
    if ((size_t)length < sizeof small) {
        va_end(again);
        sink(environment, instance_name, status, category, message, small);
        return;
    }
    char *large = malloc((size_t)length + 1);
    if (large == NULL) {
        va_end(again);
        sink(environment, instance_name, status, category, message, small);
        return;
    }
    vsnprintf(large, (size_t)length + 1, message, again);
    va_end(again);
    sink(environment, instance_name, status, category, message, large);
    free(large);
}

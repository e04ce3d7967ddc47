/* Status names and the mt_error helpers (DESIGN.md, "C conventions"). */
#include "meshtune/common.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

const char *mt_status_str(mt_status s)
{
    switch (s) {
    case MT_OK: return "ok";
    case MT_EINVAL: return "invalid argument";
    case MT_ECONFIG: return "configuration error";
    case MT_EIO: return "input/output error";
    case MT_ENOMEM: return "out of memory";
    case MT_EGEOM: return "impossible geometry";
    case MT_ENUMERIC: return "numerical failure";
    default: return "unknown status";
    }
}

void mt_error_clear(mt_error *e)
{
    if (e)
        memset(e, 0, sizeof *e);
}

mt_status mt_error_set(mt_error *e, mt_status code, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        e->code = code;
        va_start(ap, fmt);
        vsnprintf(e->message, sizeof e->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

char *mt_error_format(const mt_error *e, char *buf, size_t len)
{
    size_t n = 0;
    if (!len)
        return buf;
    buf[0] = '\0';
#define APPEND(...)                                                    \
    do {                                                               \
        if (n < len) {                                                 \
            int k_ = snprintf(buf + n, len - n, __VA_ARGS__);          \
            if (k_ > 0)                                                \
                n += (size_t)k_;                                       \
        }                                                              \
    } while (0)
    if (e->file[0]) {
        APPEND("%s", e->file);
        if (e->line > 0)
            APPEND(":%d", e->line);
        APPEND(": ");
    }
    if (e->path[0])
        APPEND("%s: ", e->path);
    APPEND("%s", e->message[0] ? e->message : mt_status_str(e->code));
    if (e->range[0])
        APPEND(" (accepted: %s)", e->range);
#undef APPEND
    return buf;
}

void mt_error_prefix(mt_error *e, const char *prefix)
{
    if (!e)
        return;
    char old[MT_MSG_LEN];
    memcpy(old, e->message, sizeof old);
    size_t p = strlen(prefix);
    if (p >= sizeof e->message)
        p = sizeof e->message - 1;
    memcpy(e->message, prefix, p);
    size_t rest = sizeof e->message - 1 - p;
    size_t o = strnlen(old, sizeof old);
    if (o > rest)
        o = rest;
    memcpy(e->message + p, old, o);
    e->message[p + o] = '\0';
}

mt_status mt_error_at(mt_error *e, mt_status code, const char *file, const char *path, int line, const char *range,
                      const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mt_status s = mt_error_vat(e, code, file, path, line, range, fmt, ap);
    va_end(ap);
    return s;
}

mt_status mt_error_vat(mt_error *e, mt_status code, const char *file, const char *path, int line, const char *range,
                       const char *fmt, va_list ap)
{
    if (!e)
        return code;
    e->code = code;
    vsnprintf(e->message, sizeof e->message, fmt, ap);
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    snprintf(e->path, sizeof e->path, "%s", path ? path : "");
    snprintf(e->range, sizeof e->range, "%s", range ? range : "");
    e->line = line;
    return code;
}

double mt_clock(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

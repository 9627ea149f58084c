#include "util/path.h"

#include <stdio.h>

void niffi_path_format(const niffi_path *p, char *buf, size_t size)
{
    size_t n = 0;
    if (size == 0) return;
    buf[0] = 0;
    int depth = p->depth < NIFFI_PATH_DEPTH ? p->depth : NIFFI_PATH_DEPTH;
    for (int i = 0; i < depth && n < size; i++) {
        const char *sep = i ? "." : "";
        int w = p->index[i] == NIFFI_PATH_NO_INDEX
                    ? snprintf(buf + n, size - n, "%s%s", sep, p->name[i])
                    : snprintf(buf + n, size - n, "%s%s[%u]", sep, p->name[i], p->index[i]);
        if (w < 0) break;
        n += (size_t)w;
    }
}

/* Files the niff binary carries (the page of niff view and the three.js it
 * runs on), generated at build time by cmake/embed.cmake from cli/view/ and
 * third_party/three/. Each is its bytes and a NUL after them. */
#ifndef NIFF_CLI_EMBED_H
#define NIFF_CLI_EMBED_H

#include <stddef.h>

typedef struct cli_embed_file {
    const char *name; /* "view/view.js", "three/build/three.core.js", ... */
    const unsigned char *data;
    size_t size; /* without the NUL */
} cli_embed_file;

extern const cli_embed_file cli_embed_files[];
extern const size_t cli_embed_file_num;

#endif

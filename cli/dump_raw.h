/* niff dump --raw (cli/dump_raw.c). */
#ifndef NIFF_CLI_DUMP_RAW_H
#define NIFF_CLI_DUMP_RAW_H

#include <stddef.h>
#include <stdint.h>

#include "json.h"

/* Every word of `data` (niff_raw_walk) as text or, with `json`, one JSON
 * object on a line. CLI_OK, or CLI_INVALID after printing the error when
 * the FileHeader gives no list sizes. */
int cli_dump_raw(const char *name, const void *data, size_t size, int json);

/* The rows of the raw dump that lie in [from, to), with the parts they are
 * in: as text, or as the member "_damaged" (an array of parts) of the JSON
 * object open in `w`. 0, or -1 when the FileHeader gives no list sizes. */
int cli_dump_raw_range(const void *data, size_t size, uint32_t from, uint32_t to, json_writer *w);

#endif

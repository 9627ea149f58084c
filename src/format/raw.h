/* Where the FileHeader and the lists of a file lie, from the FileHeader's
 * list sizes and the lists' own tags and sizes, without reading the lists:
 * the split of niff_raw_walk, and where niff check's reader goes on after
 * a damaged list (docs/decisions.md, "Raw dump: where the lists are"). */
#ifndef NIFFI_RAW_H
#define NIFFI_RAW_H

#include <stddef.h>
#include <stdint.h>

#include "niff/niff.h"

typedef enum niffi_part_kind {
    NIFFI_PART_HEADER,
    NIFFI_PART_LIST,
    NIFFI_PART_REST
} niffi_part_kind;

/* What a part's split says about it (niffi_part.flags). */
enum {
    NIFFI_PART_TAG_OTHER = 1u << 0,      /* the tag is not the list's: placed by the FileHeader */
    NIFFI_PART_SIZES_DISAGREE = 1u << 1, /* list_size and the FileHeader's num_byte differ */
    NIFFI_PART_TOOK_OWN = 1u << 2,       /* ... and the split took list_size */
    NIFFI_PART_PAST_END = 1u << 3,       /* the size runs past the end of the data */
    NIFFI_PART_NO_SIZE = 1u << 4,        /* neither size is usable: the part is the rest */
    NIFFI_PART_VERSION = 1u << 5,        /* FileHeader: not NIFF 1.0 / 2.0 */
    NIFFI_PART_FILE_SIZE = 1u << 6       /* FileHeader: file_size is not the data's size */
};

typedef struct niffi_part {
    niffi_part_kind kind;
    niff_list_id list;       /* NIFFI_PART_LIST */
    uint32_t start, size;    /* within the data */
    uint32_t declared;       /* the size the split took (more than `size`: PAST_END) */
    uint32_t flags;          /* NIFFI_PART_* */
    uint32_t tag, own, head; /* the tag word, list_size, the FileHeader's num_byte */
} niffi_part;

typedef struct niffi_split {
    int niff2; /* NIFF 2.0 fields are read (version, or 136+ header bytes when unknown) */
    niff_file_header header; /* its words, as far as the header's bytes go */
    int part_num;
    niffi_part part[NIFF_LIST_COUNT + 2];
} niffi_split;

/* 0, or -1 with *err set (the FileHeader gives no list sizes). */
int niffi_split_lists(const uint8_t *data, size_t size, niffi_split *s, niff_error *err);

/* What reading on past a damaged list found (niffi_read_salvage). */
typedef struct niffi_salvage {
    const niff_error *first; /* the reader's error: its list is not read again */
    int lists;               /* lists in the split */
    int damaged_num;         /* ... that did not read */
    niff_list_id damaged[NIFF_LIST_COUNT + 1];
    int fault_num; /* the errors of the lists read again */
    niff_error fault[NIFF_LIST_COUNT + 1];
    int incomplete; /* out of memory or a limit: it stopped */
} niffi_salvage;

/* For a file the reader rejected with `first`: the model of the FileHeader
 * (as far as it reads) and of every list of the split (niffi_split_lists)
 * that reads on its own, in file order; the list `first` is in and every
 * list that fails are absent, and their errors are in out->fault. NULL when
 * the FileHeader does not give the list sizes or its version is unknown. */
niff_file *niffi_read_salvage(const void *data, size_t size, const niff_read_opts *opts,
                              const niff_error *first, niffi_salvage *out);

#endif

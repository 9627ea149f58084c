/* Every diagnostic code libniff can report, in one table.
 *
 * X(name, number, severity, summary). The number is stable and printed as
 * E<number> (errors) or W<number> (warnings); docs/codes.md lists them all.
 * Ranges: 01xx reading / container structure, 02xx resources and I/O,
 * 03xx structure rules of the checker, 04xx references, 05xx envelope
 * semantics, 06xx other semantic rules, 07xx importing (niff/import.h), 09xx the
 * NVF writer (niff/nvf.h), 11xx rendering (niff/render.h). */
#ifndef NIFF_CODES_H
#define NIFF_CODES_H

#define NIFF_CODES(X)                                                                     \
    X(OK, 0, ERROR, "no error")                                                           \
    /* reading: the bytes do not follow the layout */                                     \
    X(TRUNCATED, 101, ERROR, "data ends inside a structure")                              \
    X(BAD_TAG, 102, ERROR, "tag word is not the one this structure needs")                \
    X(UNKNOWN_LIST, 103, ERROR, "unknown list tag")                                       \
    X(DUPLICATE_LIST, 104, ERROR, "list appears twice")                                   \
    X(ELEMENT_SIZE, 105, ERROR, "element size disagrees with its contents")               \
    X(LIST_SIZE, 106, ERROR, "list size disagrees with its contents")                     \
    X(SIZE_ARRAY, 107, ERROR, "per-element size array entry disagrees with the element")  \
    X(FILE_SIZE, 108, ERROR, "file_size disagrees with the data")                         \
    X(TRAILING_BYTES, 109, ERROR, "bytes left over after the last list")                  \
    X(VERSION, 110, ERROR, "version is neither NIFF 1.0 nor NIFF 2.0")                    \
    X(NEB_SHORT, 111, ERROR, "NintendoExtensionBlock shorter than its NIFF 2.0 fields")   \
    X(EXT_SIZE, 112, ERROR, "extension block size runs past its structure")               \
    X(NAME_STRING, 113, ERROR, "name string is not NUL padded")                           \
    X(ANIM_FORM, 114, ERROR, "reference area form flags FULL and KEY both set")           \
    X(AREA_SIZE, 115, ERROR, "sub-area size disagrees with its contents")                 \
    X(NIFF2_LIST_IN_NIFF1, 116, ERROR, "NIFF 2.0 list in a NIFF 1.0 file")                \
    X(NOT_NIFF, 117, ERROR, "not a NIFF file: the bytes are another known format")        \
    /* resources and I/O */                                                               \
    X(LIMIT_FILE_SIZE, 201, ERROR, "file larger than the max_file_size limit")            \
    X(LIMIT_COUNT, 202, ERROR, "count larger than the max_count limit")                   \
    X(LIMIT_ALLOC, 203, ERROR, "model would allocate more than the max_alloc limit")      \
    X(OUT_OF_MEMORY, 204, ERROR, "out of memory")                                         \
    X(IO, 205, ERROR, "cannot read or write the file")                                    \
    X(INVALID_ARGUMENT, 206, ERROR, "invalid argument")                                   \
    X(MODEL, 207, ERROR, "model cannot be written (inconsistent counts or sizes)")        \
    /* importing: the scene description or the model file */                              \
    X(IMPORT_SOURCE, 701, ERROR, "the model file cannot be read")                         \
    X(IMPORT_SCENE, 702, ERROR, "scene description is inconsistent")                      \
    X(IMPORT_GEOMETRY, 703, ERROR, "mesh geometry cannot be imported")                    \
    X(IMPORT_WEIGHTS, 704, ERROR, "a skinned vertex has no usable weight")                \
    /* NVF writer (niff/nvf.h): what NVF or the writer cannot express */                  \
    X(NVF_RANGE, 901, ERROR, "coordinate outside the NVF s16 range at this scale")        \
    X(NVF_ENVELOPE, 902, ERROR, "the NVF writer cannot express this envelope")            \
    X(NVF_IK, 903, ERROR, "the NVF writer cannot express this IK chain")                  \
    X(NVF_SHAPE_ANIM, 904, ERROR, "NVF writer: shape animation of an envelope")           \
    X(NVF_BILLBOARD, 905, ERROR, "NVF has no billboard node")                             \
    X(NVF_ROTATION, 906, ERROR, "NVF writer: this rotation channel")                      \
    X(NVF_CONSTRAINT, 907, ERROR, "the NVF writer cannot express this constraint")        \
    X(NVF_TEXTURE, 908, ERROR, "a texture does not fit TMEM as NVF stores it")            \
    X(NVF_EXTERNAL, 909, ERROR, "NVF holds no external references")                       \
    X(NVF_LIMIT, 910, ERROR, "the scene exceeds the range of an NVF field")               \
    /* 10xx: niff build (JSON in), upgrade, optimize */                                   \
    X(JSON_SYNTAX, 1001, ERROR, "the text is not JSON")                                   \
    X(JSON_VALUE, 1002, ERROR, "a JSON value is not what its field holds")                \
    X(JSON_MEMBER, 1003, ERROR, "a JSON member is missing or unknown")                    \
    X(READ_ON, 1004, WARNING, "check read on past a damaged structure")                   \
    X(UPGRADE_INPUT, 1010, ERROR, "the model cannot be upgraded to NIFF 2.0")             \
    X(OPTIMIZE_INPUT, 1011, ERROR, "an index niff optimize would follow is out of range") \
    /* rendering: what a picture cannot be made with */                                   \
    X(RENDER_CAMERA, 1101, ERROR, "the Cam asked for does not exist")                     \
    X(RENDER_OPTION, 1102, ERROR, "a render option the file or the limits cannot meet")   \
    X(RENDER_NO_PNG, 1103, ERROR, "this build writes no PNG (built without libspng)")     \
    /* 03xx-06xx: rules of the checker (src/check*.c), listed in docs/codes.md */         \
    NIFF_CHECK_CODES(X)                                                                   \
    /* 08xx: what the N64 target refuses (check --target n64, docs/n64.md) */             \
    NIFF_N64_CODES(X)

/* The checker's codes live in their own table so that its rules can grow
 * without touching the reader's. */
#include "niff/check_codes.h"
#include "niff/n64_codes.h"

typedef enum niff_severity { NIFF_SEVERITY_ERROR, NIFF_SEVERITY_WARNING } niff_severity;

typedef enum niff_code {
#define NIFF_CODE_ENUM_(name, num, sev, text) NIFF_E_##name = num,
    NIFF_CODES(NIFF_CODE_ENUM_)
#undef NIFF_CODE_ENUM_
        NIFF_E_END_
} niff_code;

#endif

/* niff pose -o OUT.obj (cli/pose_obj.h): gathers the scene (niff_view),
 * poses it, writes it with niff_wavefront_export, and puts the files beside OUT,
 * the OBJ last. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/view.h>
#include <niff/wavefront.h>

#include "cli.h"
#include "pose_obj.h"

#ifndef NIFF_VERSION_STRING
#define NIFF_VERSION_STRING "unknown"
#endif

/* "niff pose ARGS..." with arguments that hold spaces quoted. */
static char *command_line(int argc, char **argv)
{
    size_t n = 32;
    for (int i = 0; i < argc; i++) n += strlen(argv[i]) * 2 + 3;
    char *s = malloc(n);
    if (!s) return NULL;
    snprintf(s, n, "niff");
    for (int i = 0; i < argc; i++) {
        size_t at = strlen(s);
        int quote = argv[i][0] == '\0' || strpbrk(argv[i], " \t'\"\n") != NULL;
        s[at++] = ' ';
        if (quote) s[at++] = '\'';
        for (const char *p = argv[i]; *p; p++) s[at++] = *p == '\n' ? ' ' : *p;
        if (quote) s[at++] = '\'';
        s[at] = '\0';
    }
    return s;
}

int cli_pose_obj(const char *out, const char *input_name, const niff_file *f,
                 const niff_mat34 *world, float frame, const niff_eval_opts *eval,
                 uint32_t envelope, int argc, char **argv)
{
    niff_error err;
    niff_view_opts vo;
    niff_wavefront_opts oo;
    niff_view *v = NULL;
    niff_wavefront *obj = NULL;
    char *cmd = NULL, *comment = NULL, *dir = NULL, *mtl = NULL, *prefix = NULL;
    int rc = CLI_INVALID, to_stdout = strcmp(out, "-") == 0;

    memset(&vo, 0, sizeof vo);
    vo.eval = *eval;
    v = niff_view_create(f, &vo, &err);
    if (!v) {
        cli_print_diagnostic(stderr, input_name, &err);
        goto done;
    }
    niff_view_pose(v, world, frame);
    for (uint32_t i = 0; i < v->note_num; i++)
        fprintf(stderr, "%s: note: %s\n", input_name, v->note[i].message);

    /* the files beside OUT: OUT's name without .obj, plus .mtl and _N.png */
    const char *slash = strrchr(out, '/'), *base = slash ? slash + 1 : out;
    size_t dir_len = (size_t)(base - out), stem = strlen(base);
    if (stem >= 4 && (strcmp(base + stem - 4, ".obj") == 0 || strcmp(base + stem - 4, ".OBJ") == 0))
        stem -= 4;
    cmd = command_line(argc, argv);
    dir = malloc(dir_len + 1);
    mtl = malloc(stem + 8);
    prefix = malloc(stem + 8);
    comment = cmd ? malloc(strlen(cmd) + 160) : NULL;
    if (!cmd || !dir || !mtl || !prefix || !comment) goto done;
    memcpy(dir, out, dir_len);
    dir[dir_len] = '\0';
    snprintf(mtl, stem + 8, "%.*s.mtl", (int)stem, base);
    snprintf(prefix, stem + 8, "%.*s_", (int)stem, base);
    snprintf(comment, strlen(cmd) + 160,
             "%s\nniff %s: every Shape posed at frame %.9g (TriGroups, ClusterShapes, Envelopes)%s",
             cmd, NIFF_VERSION_STRING, (double)frame,
             to_stdout ? "; on standard output, so without materials" : "");

    memset(&oo, 0, sizeof oo);
    oo.flags = to_stdout ? NIFF_WAVEFRONT_NO_MATERIALS : 0u;
    if (envelope != NIFF_NONE) {
        oo.flags |= NIFF_WAVEFRONT_ONE_ENVELOPE;
        oo.envelope = envelope;
    }
    oo.mtl_name = mtl;
    oo.image_prefix = prefix;
    oo.comment = comment;
    obj = niff_wavefront_export(v, &oo, &err);
    if (!obj) {
        cli_print_diagnostic(stderr, input_name, &err);
        goto done;
    }
    if (obj->image_fail)
        fprintf(stderr,
                "%s: note: %u texture image(s) not written (this build has no PNG support)\n",
                input_name, (unsigned)obj->image_fail);
    /* the MTL and PNGs first, the OBJ (which names them) last */
    for (uint32_t i = 1; i < obj->file_num; i++) {
        const niff_wavefront_file *file = &obj->file[i];
        size_t n = dir_len + strlen(file->name) + 1;
        char *path = malloc(n);
        if (!path) goto done;
        snprintf(path, n, "%s%s", dir, file->name);
        int w = cli_write(path, file->data, file->size);
        free(path);
        if (w != CLI_OK) goto done;
    }
    if (cli_write(out, obj->file[0].data, obj->file[0].size) != CLI_OK) goto done;
    rc = CLI_OK;
done:
    niff_wavefront_free(obj);
    niff_view_free(v);
    free(cmd);
    free(comment);
    free(dir);
    free(mtl);
    free(prefix);
    return rc;
}

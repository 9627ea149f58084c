/* niff pose -o OUT.obj: the whole posed scene as OBJ + MTL + PNG files
 * (cli/pose_obj.c, on niff_view and niff_obj_export). */
#ifndef NIFF_CLI_POSE_OBJ_H
#define NIFF_CLI_POSE_OBJ_H

#include <niff/eval.h>

/* Writes every mesh of f posed by `world` at `frame` (shape animation) to
 * `out` ("-": standard output, then without materials), the MTL and PNG
 * files beside it, the command line (argc, argv: the command's) in its
 * header. envelope: NIFF_NONE for the whole scene, else only that
 * Envelope. Returns CLI_OK or CLI_INVALID after printing why. */
int cli_pose_obj(const char *out, const char *input_name, const niff_file *f,
                 const niff_mat34 *world, float frame, const niff_eval_opts *eval,
                 uint32_t envelope, int argc, char **argv);

#endif

/* niff: the command-line tool. main() dispatches on the first argument
 * through the command table; shared helpers for the commands live here too. */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#include <niff/check.h>
#include <niff/eval.h>

#ifndef NIFF_VERSION_STRING
#define NIFF_VERSION_STRING "unknown"
#endif

/* X(name, one-line help): cli_<name>() in cli/<name>.c (help: here). One line per command. */
#define CLI_COMMANDS(X)                                                                  \
    X(info, "what files hold: counts, envelopes, textures, node tree, animation")        \
    X(dump, "every field of files, as text or JSON")                                     \
    X(rewrite, "read a file and write it again (atomically, byte for byte)")             \
    X(check, "check files against the NIFF rules (compiler-style diagnostics)")          \
    X(pose, "the scene posed at a time: OBJ, or node matrices and envelopes as JSON")    \
    X(export, "the file as glTF 2.0 (.glb or .gltf): meshes, skins, animation")          \
    X(import, "a rigged model read by Assimp (glTF, FBX, .x, ...) as NIFF 2.0")          \
    X(render, "a PNG picture of the posed scene, or a contact sheet of its frames")      \
    X(view, "one HTML page that shows the file in a browser (three.js, offline)")        \
    X(to_nvf, "the file as NVF, the format Nintendo's N64 NVF runtime loads")            \
    X(build, "a NIFF file from the JSON of niff dump --json (edit, then build)")         \
    X(upgrade, "a NIFF 1.0 file as NIFF 2.0 (niff1to2); 2.0 files are copied")           \
    X(optimize, "a smaller file that shows the same: merged entries, ordered triangles") \
    X(help, "the commands, or one command's arguments (niff help COMMAND)")

#define CLI_DECLARE_(name, help) int cli_##name(int argc, char **argv);
CLI_COMMANDS(CLI_DECLARE_)
#undef CLI_DECLARE_

typedef struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *help;
} cli_command;

static const cli_command commands[] = {
#define CLI_ENTRY_(name, help) {#name, cli_##name, help},
    CLI_COMMANDS(CLI_ENTRY_)
#undef CLI_ENTRY_
};

#define COMMAND_NUM (sizeof commands / sizeof commands[0])

/* `niff --version`'s second line: the optional parts built in, yes or no each. Assimp is
 * niff-import's (niff runs it as a child for niff import); meshoptimizer the CLI's. */
static void print_features(FILE *out)
{
#if defined(NIFF_HAVE_ASSIMP) || defined(NIFF_IMPORT_HELPER)
    const char *assimp = "yes";
#else
    const char *assimp = "no";
#endif
#ifdef NIFF_HAVE_MESHOPT
    const char *meshopt = "yes";
#else
    const char *meshopt = "no";
#endif
    fprintf(out, "features: png %s, assimp %s, meshoptimizer %s\n",
            niff_features() & NIFF_FEATURE_PNG ? "yes" : "no", assimp, meshopt);
}

int cli_is_help(const char *arg)
{
    return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0;
}

/* cli_parse (more = 0) and cli_parse_n (more = 1). */
static int parse(int argc, char **argv, const cli_spec *spec, int more, int *flag_set,
                 const char **operand, int *operand_num)
{
    int n = 0, options_done = 0;
    *operand_num = 0;
    for (int i = 0; spec->flags && spec->flags[i]; i++) flag_set[i] = 0;
    for (int a = 1; a < argc; a++) {
        const char *arg = argv[a];
        if (!options_done && strcmp(arg, "--") == 0) {
            options_done = 1;
        } else if (!options_done && cli_is_help(arg)) {
            printf("usage: niff %s %s\n\n%s", argv[0], spec->usage, spec->description);
            return CLI_HELP_SHOWN;
        } else if (!options_done && arg[0] == '-' && arg[1] != '\0') {
            int i = 0;
            while (spec->flags && spec->flags[i] && strcmp(spec->flags[i], arg) != 0) i++;
            if (!spec->flags || !spec->flags[i])
                return cli_usage_error(argv[0], spec->usage, "unknown option '%s'", arg);
            flag_set[i] = 1;
        } else if (n == spec->positional && !more) {
            return cli_usage_error(argv[0], spec->usage, "unexpected argument '%s'", arg);
        } else {
            operand[n++] = arg;
        }
    }
    if (n < spec->positional)
        return cli_usage_error(argv[0], spec->usage, "missing %s",
                               n == 0 ? "arguments" : "argument");
    *operand_num = n;
    return CLI_OK;
}

int cli_parse(int argc, char **argv, const cli_spec *spec, int *flag_set, const char **operand)
{
    int n;
    return parse(argc, argv, spec, 0, flag_set, operand, &n);
}

int cli_parse_n(int argc, char **argv, const cli_spec *spec, int *flag_set, const char **operand,
                int *operand_num)
{
    return parse(argc, argv, spec, 1, flag_set, operand, operand_num);
}

int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "niff %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nusage: niff %s %s\n", cmd, usage);
    return CLI_USAGE;
}

int cli_usage_error_in(const char *cmd, const char *usage, const char *file, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "niff %s: %s: ", cmd, file);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nusage: niff %s %s\n", cmd, usage);
    return CLI_USAGE;
}

void cli_print_diagnostic(FILE *out, const char *file, const niff_error *err)
{
    char line[NIFF_PATH_MAX + NIFF_MESSAGE_MAX + 64];
    niff_check_format(err, line, sizeof line);
    fprintf(out, "%s:%s%s\n", file, err->has_offset ? "" : " ", line);
}

void cli_report(const char *file, niff_code code, const char *fmt, ...)
{
    niff_error err;
    va_list ap;
    memset(&err, 0, sizeof err);
    err.code = code;
    err.severity = niff_code_severity(code);
    va_start(ap, fmt);
    vsnprintf(err.message, sizeof err.message, fmt, ap);
    va_end(ap);
    cli_print_diagnostic(stderr, file, &err);
}

static void print_help(FILE *out)
{
    fprintf(out, "usage: niff COMMAND [ARGS]   (niff help COMMAND for its arguments)\n"
                 "       niff help | --help | --version\n\n"
                 "Read, inspect and write Nintendo 64 NIFF 1.0/2.0 files.\n\ncommands:\n");
    for (size_t i = 0; i < COMMAND_NUM; i++) {
        char name[16];
        snprintf(name, sizeof name, "%s", commands[i].name);
        for (char *p = name; *p; p++)
            if (*p == '_') *p = '-';
        fprintf(out, "  %-10s %s\n", name, commands[i].help);
    }
    fprintf(out, "\nA FILE may be - for standard input, an output - for standard output.\n"
                 "exit codes: 0 ok, 1 invalid input or I/O error, 2 usage error\n");
}

/* A command's name as typed: '_' in the table is '-' (to_nvf is to-nvf). */
static int same_command(const char *typed, const char *name)
{
    for (; *typed && *name; typed++, name++)
        if (*typed != (*name == '_' ? '-' : *name)) return 0;
    return *typed == *name;
}

static const cli_command *find_command(const char *name)
{
    for (size_t i = 0; i < COMMAND_NUM; i++)
        if (same_command(name, commands[i].name)) return &commands[i];
    return NULL;
}

/* niff help [COMMAND]: the overview, or what `niff COMMAND --help` prints. */
int cli_help(int argc, char **argv)
{
    static const char usage[] = "[COMMAND]";
    if (argc == 1 || (argc == 2 && cli_is_help(argv[1]))) {
        print_help(stdout);
        return CLI_OK;
    }
    if (argc > 2) return cli_usage_error("help", usage, "unexpected argument '%s'", argv[2]);
    const cli_command *c = find_command(argv[1]);
    if (!c)
        return cli_usage_error("help", usage, "no command '%s' (niff help lists them)", argv[1]);
    if (c->run == cli_help) return cli_help(1, argv);
    char help_flag[] = "--help";
    char *args[3] = {argv[1], help_flag, NULL};
    return c->run(2, args);
}

static int run(int argc, char **argv)
{
    if (argc < 2) {
        print_help(stderr);
        return CLI_USAGE;
    }
    if (cli_is_help(argv[1])) {
        print_help(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("niff %s (libniff %s)\n", NIFF_VERSION_STRING, niff_version_string());
        print_features(stdout);
        return CLI_OK;
    }
    const cli_command *c = find_command(argv[1]);
    if (c) return c->run(argc - 1, argv + 1);
    fprintf(stderr, "niff: unknown command '%s' (niff help lists them)\n", argv[1]);
    return CLI_USAGE;
}

int main(int argc, char **argv)
{
    cli_guard_signals();
    /* The envelope kernels' level (docs/cli.md): the tool's variable, not the library's. */
    niff_simd_select(niff_simd_parse(getenv("NIFF_SIMD")));
#ifdef NIFF_IMPORT_CHILD
    /* niff-import: the command niff import runs as a child (cli/import_run.c) */
    (void)run;
    return cli_finish(cli_import(argc, argv));
#else
    return cli_finish(run(argc, argv));
#endif
}

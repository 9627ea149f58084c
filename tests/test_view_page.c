/* niff view, run as a program on the bundled arm (no browser needed): the
 * page holds the GLB that niff_gltf_export writes (base64), exactly the JSON
 * that `info --json`, `check --json` and `export --json` print, the envelope
 * data of every vertex, the unmodified three.js files and their licence, and
 * the title; -o - gives the same page; without -o it goes to a new temporary
 * directory and is opened with xdg-open; bad input and usage errors exit 1
 * and 2 and leave no file behind. The page in a browser: tests/browser/. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <niff/gltf.h>
#include <niff/niff.h>

#include "test.h"
#include "test_util.h"

#define ARM NIFF_SOURCE_DIR "/examples/arm.niff"

static char *base64(const unsigned char *p, size_t n)
{
    static const char digit[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char *out = malloc((n + 2) / 3 * 4 + 1), *o = out;
    if (!out) return NULL;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)p[i] << 16 | (i + 1 < n ? (uint32_t)p[i + 1] << 8 : 0) |
                     (i + 2 < n ? p[i + 2] : 0);
        *o++ = digit[v >> 18 & 63];
        *o++ = digit[v >> 12 & 63];
        *o++ = i + 1 < n ? digit[v >> 6 & 63] : '=';
        *o++ = i + 2 < n ? digit[v & 63] : '=';
    }
    *o = '\0';
    return out;
}

/* The text of the page's element <script ... id="ID">TEXT</script>, malloc'd. */
static char *element(const char *page, const char *id)
{
    char open[128];
    snprintf(open, sizeof open, " id=\"%s\">", id);
    const char *a = strstr(page, open);
    if (!a) return NULL;
    a += strlen(open);
    const char *b = strstr(a, "</script>");
    if (!b) return NULL;
    char *s = malloc((size_t)(b - a) + 1);
    if (!s) return NULL;
    memcpy(s, a, (size_t)(b - a));
    s[b - a] = '\0';
    return s;
}

static size_t count(const char *s, const char *what)
{
    size_t n = 0;
    for (const char *p = strstr(s, what); p; p = strstr(p + 1, what)) n++;
    return n;
}

/* A command's one line of JSON, without its newline, equals the element. */
static void check_json_element(const char *page, const char *id, const char *const *args)
{
    run_result r = run_cli(args);
    CHECK_EQ_INT(r.status, 0);
    char *e = element(page, id);
    CHECK(e != NULL);
    if (r.out.data && e) {
        size_t n = strlen(r.out.data);
        CHECK(n > 1 && r.out.data[n - 1] == '\n');
        if (n > 0) r.out.data[n - 1] = '\0';
        if (strcmp(r.out.data, e) != 0)
            TEST_FAIL_("%s: got %.200s\nwant %.200s", id, e, r.out.data);
    }
    free(e);
    run_free(&r);
}

static void check_embedded_file(const char *page, const char *id, const char *path)
{
    size_t n = 0;
    unsigned char *data = read_file(path, &n);
    CHECK(data != NULL);
    char *want = data ? base64(data, n) : NULL, *got = element(page, id);
    CHECK(got && want && strcmp(got, want) == 0);
    free(data);
    free(want);
    free(got);
}

static void test_page(void)
{
    NEED_CLI();
    char out[512], glb[512];
    tmp_path(out, sizeof out, "arm.html");
    tmp_path(glb, sizeof glb, "arm.glb");
    /* export --json names its output: the page's report names the page */
    run_result r = run_cli(ARGS("export", ARM, "--format", "glb", "-o", out, "--json"));
    CHECK_EQ_INT(r.status, 0);
    char *export_json = r.out.data;
    r.out.data = NULL;
    run_free(&r);
    r = run_cli(ARGS("view", ARM, "-o", out));
    CHECK_EQ_INT(r.status, 0);
    CHECK(r.out.data && r.out.data[0] == '\0'); /* with -o: nothing on stdout */
    CHECK(r.err.data && r.err.data[0] == '\0'); /* the arm exports without notes */
    run_free(&r);
    test_buf page = slurp(out);
    CHECK(page.data != NULL);
    if (!page.data) {
        free(export_json);
        return;
    }
    CHECK(strncmp(page.data, "<!DOCTYPE html>\n", 16) == 0);
    CHECK(page.size > 17 && strcmp(page.data + page.size - 8, "</html>\n") == 0);
    CHECK(strstr(page.data, "<title>niff view: " ARM "</title>") != NULL);
    /* every element closed, no marker left */
    CHECK_EQ_U64(count(page.data, "<script"), 13);
    CHECK_EQ_U64(count(page.data, "</script>"), 13);
    CHECK(strstr(page.data, "<!--niff:") == NULL);

    check_json_element(page.data, "niff-info", ARGS("info", ARM, "--json"));
    check_json_element(page.data, "niff-check", ARGS("check", ARM, "--json"));
    char *e = element(page.data, "niff-export");
    size_t n = export_json ? strlen(export_json) : 0;
    CHECK(e && n > 1 && strlen(e) == n - 1 && strncmp(e, export_json, n - 1) == 0);
    CHECK(e && strstr(e, ",\"seconds_per_frame\":0.033333335,") &&
          strstr(e, ",\"frames\":{\"first\":0,\"last\":0,"));
    free(e);
    free(export_json);

    /* the GLB: what niff_gltf_export writes with the default options */
    niff_error err;
    niff_file *f = niff_read_file(ARM, NULL, &err);
    CHECK(f != NULL);
    niff_gltf *g = f ? niff_gltf_export(f, NULL, &err) : NULL;
    CHECK(g != NULL);
    if (g) {
        char *want = base64(g->data, g->size), *got = element(page.data, "niff-glb");
        CHECK(got && want && strcmp(got, want) == 0);
        free(want);
        free(got);
    }
    niff_gltf_free(g);
    niff_free(f);

    /* the envelope: the arm's one mesh (make_examples.c): two FullWeightedParts of two rings
     * (8 vertices) on shoulder and elbow, the WeightedPart (rings 2 and 4, 75 % and 25 % of
     * the shoulder), the MorphPart (ring 3); 35 mesh vertices, as the GLB has them */
    e = element(page.data, "niff-envelope");
    CHECK(e &&
          strncmp(e,
                  "{\"meshes\":[{\"gltf_mesh\":0,\"obj\":2,\"shape\":0,\"geometry\":\"envelope\","
                  "\"geometry_index\":0,\"vertices\":35,\"parts\":["
                  "{\"kind\":\"full_weighted\",\"index\":0,\"nodes\":[0],\"vertices\":8,"
                  "\"weights\":null},"
                  "{\"kind\":\"full_weighted\",\"index\":1,\"nodes\":[1],\"vertices\":8,"
                  "\"weights\":null},"
                  "{\"kind\":\"weighted\",\"index\":0,\"nodes\":[0,1],\"vertices\":8,"
                  "\"weights\":[0.75,0.75,0.75,0.75,0.25,0.25,0.25,0.25,"
                  "0.25,0.25,0.25,0.25,0.75,0.75,0.75,0.75]},"
                  "{\"kind\":\"morph\",\"index\":0,\"nodes\":[0,1],\"vertices\":4,"
                  "\"weights\":null}],\"vertex_part\":[",
                  380) == 0);
    free(e);

    /* three.js as the repository has it, and its licence */
    static const char *const three[] = {
        "build/three.core.js",
        "build/three.module.js",
        "examples/jsm/utils/BufferGeometryUtils.js",
        "examples/jsm/utils/SkeletonUtils.js",
        "examples/jsm/loaders/GLTFLoader.js",
        "examples/jsm/controls/OrbitControls.js",
    };
    for (size_t i = 0; i < sizeof three / sizeof three[0]; i++) {
        char id[128], path[512];
        snprintf(id, sizeof id, "three:%s", three[i]);
        snprintf(path, sizeof path, "%s/third_party/three/%s", NIFF_SOURCE_DIR, three[i]);
        check_embedded_file(page.data, id, path);
    }
    e = element(page.data, "three-license");
    CHECK(e && strncmp(e, "The MIT License\n\nCopyright © 2010-2026 three.js authors\n", 56) == 0);
    free(e);

    /* -o -: the same page, its report naming <stdout> */
    r = run_cli(ARGS("view", ARM, "-o", "-"));
    CHECK_EQ_INT(r.status, 0);
    char from[600], to[64] = "\"output\":\"\\u003cstdout>\""; /* '<' escaped in the page */
    snprintf(from, sizeof from, "\"output\":\"%s\"", out);
    char *at = strstr(page.data, from);
    CHECK(at != NULL && count(page.data, from) == 1);
    if (at && r.out.data) {
        size_t head = (size_t)(at - page.data), fl = strlen(from), tl = strlen(to);
        CHECK_EQ_U64(r.out.size, page.size - fl + tl);
        CHECK(r.out.size > head + tl && memcmp(r.out.data, page.data, head) == 0 &&
              memcmp(r.out.data + head, to, tl) == 0 &&
              memcmp(r.out.data + head + tl, at + fl, page.size - head - fl) == 0);
    }
    run_free(&r);
    free(page.data);
}

/* Files directly in dir (. and .. aside); -1 if it cannot be read. */
static int entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
    closedir(d);
    return n;
}

static void test_temporary(void)
{
    NEED_CLI();
    char tmp[512], prefix[600];
    tmp_path(tmp, sizeof tmp, "t");
    CHECK(mkdir(tmp, 0700) == 0);
    setenv("TMPDIR", tmp, 1);
    run_result r = run_cli(ARGS("view", ARM, "--no-open"));
    CHECK_EQ_INT(r.status, 0);
    snprintf(prefix, sizeof prefix, "%s/niff-view-", tmp);
    size_t n = r.out.data ? strlen(r.out.data) : 0;
    CHECK(n > strlen(prefix) + 10 && strncmp(r.out.data, prefix, strlen(prefix)) == 0 &&
          strcmp(r.out.data + n - 10, "/arm.html\n") == 0);
    if (n > 1) {
        r.out.data[n - 1] = '\0';
        test_buf page = slurp(r.out.data);
        CHECK(page.data && strstr(page.data, "<title>niff view: " ARM "</title>"));
        free(page.data);
    }
    CHECK_EQ_INT(entries(tmp), 1);
    run_free(&r);
    unsetenv("TMPDIR");
}

/* Without -o and --no-open, xdg-open (here a script that notes its argument)
 * gets the page's path; niff does not wait for it. */
static void test_opens(void)
{
    NEED_CLI();
    if (NIFF_EMULATOR[0]) SKIP("the opener would be started by the emulated niff");
    char bin[512], opener[600], noted[512], tmp[512], script[2048], path[1000];
    tmp_path(bin, sizeof bin, "bin");
    tmp_path(noted, sizeof noted, "opened.txt");
    tmp_path(tmp, sizeof tmp, "t2");
    CHECK(mkdir(bin, 0700) == 0 && mkdir(tmp, 0700) == 0);
    snprintf(opener, sizeof opener, "%s/xdg-open", bin);
    snprintf(script, sizeof script,
             "#!/bin/sh\nprintf '%%s\\n' \"$1\" > '%s.part'\nmv '%s.part' '%s'\n", noted, noted,
             noted);
    FILE *fp = fopen(opener, "w");
    CHECK(fp && fputs(script, fp) >= 0 && fclose(fp) == 0 && chmod(opener, 0700) == 0);
    const char *old = getenv("PATH");
    char *saved = old ? strdup(old) : NULL;
    snprintf(path, sizeof path, "%s:%s", bin, old ? old : "/usr/bin:/bin");
    setenv("PATH", path, 1);
    setenv("TMPDIR", tmp, 1);
    run_result r = run_cli(ARGS("view", ARM));
    CHECK_EQ_INT(r.status, 0);
    /* the script runs after niff has exited, or about then */
    test_buf got = {NULL, 0};
    for (int i = 0; i < 200 && !got.data; i++) {
        struct timespec ts = {0, 50 * 1000 * 1000};
        got = slurp(noted);
        if (!got.data) nanosleep(&ts, NULL);
    }
    CHECK(got.data && r.out.data && strcmp(got.data, r.out.data) == 0);
    free(got.data);
    run_free(&r);
    if (saved) setenv("PATH", saved, 1);
    free(saved);
    unsetenv("TMPDIR");
}

static void test_errors(void)
{
    NEED_CLI();
    static const char *const usage[][6] = {
        {"view", NULL},
        {"view", ARM, ARM, NULL},
        {"view", ARM, "--json", NULL},
        {"view", ARM, "-o", NULL},
        {"view", ARM, "-o", "x.html", "--no-open"},
    };
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        run_result r = run_cli(usage[i]);
        CHECK_EQ_INT(r.status, 2);
        CHECK(r.err.data && strncmp(r.err.data, "niff view: ", 11) == 0 &&
              strstr(r.err.data, "\nusage: niff view FILE [-o OUT.html|-] [--no-open]\n"));
        run_free(&r);
    }
    /* not a NIFF file, and no file at all: one diagnostic, exit 1, nothing written */
    char bad[512], out[512], tmp[512], missing[512];
    tmp_path(bad, sizeof bad, "bad.niff");
    tmp_path(out, sizeof out, "bad.html");
    tmp_path(tmp, sizeof tmp, "t3");
    tmp_path(missing, sizeof missing, "missing.niff");
    CHECK(mkdir(tmp, 0700) == 0);
    FILE *fp = fopen(bad, "wb");
    CHECK(fp && fputs("not a NIFF file at all, just some text", fp) >= 0 && fclose(fp) == 0);
    run_result r = run_cli(ARGS("view", bad, "-o", out));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strncmp(r.err.data, bad, strlen(bad)) == 0 &&
          strstr(r.err.data, ": error E") && count(r.err.data, "\n") == 1);
    CHECK(access(out, F_OK) != 0);
    run_free(&r);
    setenv("TMPDIR", tmp, 1);
    r = run_cli(ARGS("view", bad, "--no-open"));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.out.data && r.out.data[0] == '\0');
    CHECK_EQ_INT(entries(tmp), 0);
    run_free(&r);
    r = run_cli(ARGS("view", missing));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strstr(r.err.data, "error E0205") && strstr(r.err.data, "cannot open"));
    CHECK_EQ_INT(entries(tmp), 0);
    run_free(&r);
    unsetenv("TMPDIR");
    /* a page that cannot be written: exit 1, the diagnostic names it */
    char nodir[600];
    snprintf(nodir, sizeof nodir, "%s/no/such/dir.html", tmpdir);
    r = run_cli(ARGS("view", ARM, "-o", nodir));
    CHECK_EQ_INT(r.status, 1);
    CHECK(r.err.data && strncmp(r.err.data, nodir, strlen(nodir)) == 0);
    run_free(&r);
}

static void test_help(void)
{
    NEED_CLI();
    run_result r = run_cli(ARGS("help", "view"));
    CHECK_EQ_INT(r.status, 0);
    static const char head[] = "usage: niff view FILE [-o OUT.html|-] [--no-open]\n";
    CHECK(r.out.data && strncmp(r.out.data, head, strlen(head)) == 0);
    CHECK(r.out.data && strstr(r.out.data, "\n  -o OUT.html ") &&
          strstr(r.out.data, "\n  --no-open ") && strstr(r.out.data, "\n  (no -o) "));
    run_free(&r);
    r = run_cli(ARGS("help"));
    CHECK(r.out.data && strstr(r.out.data, "\n  view       one HTML page"));
    run_free(&r);
}

int main(void)
{
    if (make_tmpdir("niff_test_view_page") != 0) return 1;
    RUN(test_page);
    RUN(test_temporary);
    RUN(test_opens);
    RUN(test_errors);
    RUN(test_help);
    remove_tmpdir();
    return test_summary();
}

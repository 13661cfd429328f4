/* fuzz-scene.c — libFuzzer harness for scene files and --set strings.
 * Input: scene text, optionally followed by a line "%%" and one --set
 * string per line. Checks: no crash/UB (sanitizers), errors are one
 * line, and an accepted scene prints, reads back, and prints the same. */
#include "config.h"
#include "fuzz-common.h"

#define MAX_SETS 8

static char *print_scene(const sand_scene *s)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp || sand_scene_print(s, fp)) abort();
    fclose(fp);
    return buf;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = '\0';
    const char *sets[MAX_SETS];
    int n_sets = 0;
    char *sep = strstr(text, "\n%%\n");
    if (sep) {
        sep[1] = '\0'; /* the scene keeps its last newline */
        for (char *p = sep + 4; *p && n_sets < MAX_SETS;) {
            char *nl = strchr(p, '\n');
            if (nl) *nl = '\0';
            sets[n_sets++] = p;
            if (!nl) break;
            p = nl + 1;
        }
    }
    /* A file beside the scene, for geometry kind "file" and @include. */
    static const char xyz[] = "2\nProperties=id:I:1:radius:R:1:pos:R:3 Time=0\n"
                              "0 6e-5 0 0 0\n1 6e-5 1.2e-4 0 0\n";
    char path[256], xpath[256];
    fuzz_file("g.xyz", (const uint8_t *)xyz, sizeof xyz - 1, xpath, sizeof xpath);
    fuzz_file("scene.cfg", (const uint8_t *)text, strlen(text), path, sizeof path);

    sand_scene *s = calloc(1, sizeof *s), *t = calloc(1, sizeof *t);
    if (sand_scene_load(s, path, sets, n_sets) == SAND_OK) {
        char *p1 = print_scene(s);
        if (sand_scene_parse(t, p1, "printed", NULL, 0) != SAND_OK) {
            fprintf(stderr, "printed scene does not read back: %s\n---\n%s", sand_errmsg(), p1);
            abort();
        }
        char *p2 = print_scene(t);
        if (strcmp(p1, p2) != 0) {
            fprintf(stderr, "printed scene does not print the same:\n---\n%s---\n%s", p1, p2);
            abort();
        }
        free(p1);
        free(p2);
    } else {
        fuzz_check_error("sand_scene_load");
    }
    /* The same text from memory (no include dir, no file). */
    if (sand_scene_parse(s, text, "fuzz", sets, n_sets) != SAND_OK) fuzz_check_error("sand_scene_parse");
    free(s);
    free(t);
    free(text);
    return 0;
}

/* A main() for the fuzz harnesses without libFuzzer: runs LLVMFuzzerTestOneInput once on
 * every file named on the command line (or in a directory named there), so that the
 * committed corpora replay under gcc's AddressSanitizer and UBSan in the test suite
 * (tests/test_fuzz_corpora.py). Prints the number of inputs run. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Run the harness on one file; 0, or -1 when it cannot be read. */
static int replay_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *data = malloc(n > 0 ? (size_t)n : 1);
    const size_t got = n > 0 ? fread(data, 1, (size_t)n, f) : 0;
    fclose(f);
    LLVMFuzzerTestOneInput(data, got);
    free(data);
    return 0;
}

int main(int argc, char **argv)
{
    long runs = 0;
    for (int a = 1; a < argc; a++) {
        struct stat st;
        if (stat(argv[a], &st) != 0) {
            fprintf(stderr, "replay: cannot read '%s'\n", argv[a]);
            return 2;
        }
        if (!S_ISDIR(st.st_mode)) {
            runs += replay_file(argv[a]) == 0;
            continue;
        }
        DIR *d = opendir(argv[a]);
        struct dirent *e;
        while (d && (e = readdir(d))) {
            if (e->d_name[0] == '.') continue;
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", argv[a], e->d_name);
            runs += replay_file(path) == 0;
        }
        if (d) closedir(d);
    }
    printf("replayed %ld inputs\n", runs);
    return 0;
}

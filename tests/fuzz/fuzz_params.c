/* libFuzzer harness for the parameter-file parser: any bytes must give either a
 * parsed set of values or an error message, never a crash, overrun or hang. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "runparams.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = '\0'; /* the driver rejects files with NUL bytes before parsing */
    struct run_params rp;
    memset(&rp, 0, sizeof rp);
    struct param_def defs[64];
    const int n = runparams_defs(&rp, defs);
    int nf;
    const struct param_foreign *f = runparams_foreign(&nf);
    char err[2048];
    if (params_parse(text, "fuzz.param", defs, n, f, nf, err, sizeof err) == 0) {
        if (runparams_finish(&rp, "fuzz.param", err, sizeof err) != 0 && err[0] == '\0') abort();
    } else if (err[0] == '\0') {
        abort(); /* every refusal must say why */
    }
    free(text);
    return 0;
}

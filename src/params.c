/* Parser for GIZMO-style parameter files; see params.h. */
#include "params.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Strip leading and trailing white space in place; returns the new start. */
static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

/* Parse a whole string as one finite number; 0 on success. */
static int parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    while (isspace((unsigned char)*end)) end++;
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

/* The allowed range of a definition in words, e.g. "(0, 1]" or ">= 0". */
static const char *range_text(const struct param_def *d)
{
    static char buf[96];
    const char *lo = d->min == DBL_MIN ? "(0" : NULL;
    char lob[40], hib[40];
    if (!lo) {
        snprintf(lob, sizeof lob, "[%g", d->min);
        lo = d->min == -DBL_MAX ? "(-inf" : lob;
    }
    snprintf(hib, sizeof hib, "%g]", d->max);
    snprintf(buf, sizeof buf, "%s, %s", lo, d->max == DBL_MAX ? "inf)" : hib);
    return buf;
}

/* Check a number against a definition's range. */
static int in_range(const struct param_def *d, double v)
{
    return v >= d->min && v <= d->max;
}

/* Parse one value for definition d; on error fill err (without the file:line prefix). */
static int parse_value(const struct param_def *d, char *val, char *err, size_t errlen)
{
    double v;
    switch (d->type) {
    case PARAM_STRING:
        if (strlen(val) >= PARAM_STRLEN) {
            snprintf(err, errlen, "tag '%s': value longer than %d characters", d->tag, PARAM_STRLEN - 1);
            return -1;
        }
        strcpy((char *)d->dest, val);
        return 0;
    case PARAM_DOUBLE:
    case PARAM_INT:
        if (parse_number(val, &v)) {
            snprintf(err, errlen, "tag '%s': cannot read '%s' as a number", d->tag, val);
            return -1;
        }
        if (d->type == PARAM_INT && v != floor(v)) {
            snprintf(err, errlen, "tag '%s': '%s' is not a whole number", d->tag, val);
            return -1;
        }
        if (!in_range(d, v)) {
            snprintf(err, errlen, "tag '%s': %s is outside the allowed range %s", d->tag, val, range_text(d));
            return -1;
        }
        if (d->type == PARAM_INT)
            *(int *)d->dest = (int)v;
        else
            *(double *)d->dest = v;
        return 0;
    case PARAM_LIST: {
        struct param_list *l = d->dest;
        l->n = 0;
        for (char *tok = strtok(val, ","); tok; tok = strtok(NULL, ",")) {
            tok = trim(tok);
            if (l->n == MAX_PHASES) {
                snprintf(err, errlen, "tag '%s': more than %d entries", d->tag, MAX_PHASES);
                return -1;
            }
            if (parse_number(tok, &v)) {
                snprintf(err, errlen, "tag '%s': entry %d, cannot read '%s' as a number", d->tag, l->n + 1, tok);
                return -1;
            }
            if (!in_range(d, v)) {
                snprintf(err, errlen, "tag '%s': entry %d = %s is outside the allowed range %s", d->tag, l->n + 1,
                         tok, range_text(d));
                return -1;
            }
            l->v[l->n++] = v;
        }
        if (l->n == 0) {
            snprintf(err, errlen, "tag '%s': empty list", d->tag);
            return -1;
        }
        return 0;
    }
    }
    return -1;
}

int params_parse(const char *text, const char *filename, const struct param_def *defs, int ndefs,
                 const struct param_foreign *foreign, int nforeign, char *err, size_t errlen)
{
    int *seen_line = calloc((size_t)ndefs + 1, sizeof(int));
    char *copy = strdup(text);
    int status = 0, lineno = 0;
    char msg[PARAM_STRLEN + 200];
    char *save = NULL;
    /* strtok_r would skip empty lines and so lose line numbers: walk by hand */
    for (char *line = copy; line && status == 0; line = save) {
        char *nl = strchr(line, '\n');
        save = nl ? nl + 1 : NULL;
        if (nl) *nl = '\0';
        lineno++;
        char *pct = strchr(line, '%');
        if (pct) *pct = '\0';
        char *s = trim(line);
        if (*s == '\0') continue;
        char *val = s;
        while (*val && !isspace((unsigned char)*val)) val++;
        if (*val) *val++ = '\0';
        val = trim(val);
        int k = 0;
        while (k < ndefs && strcmp(defs[k].tag, s) != 0) k++;
        if (k == ndefs) {
            int f = 0;
            while (f < nforeign && strcmp(foreign[f].tag, s) != 0) f++;
            if (f < nforeign)
                snprintf(err, errlen, "%s:%d: tag '%s' needs a build with %s in Config.sh", filename, lineno, s,
                         foreign[f].flag);
            else
                snprintf(err, errlen, "%s:%d: unknown tag '%s'", filename, lineno, s);
            status = -1;
        } else if (seen_line[k]) {
            snprintf(err, errlen, "%s:%d: tag '%s' given twice (first on line %d)", filename, lineno, s,
                     seen_line[k]);
            status = -1;
        } else if (*val == '\0') {
            snprintf(err, errlen, "%s:%d: tag '%s' has no value", filename, lineno, s);
            status = -1;
        } else if (parse_value(&defs[k], val, msg, sizeof msg)) {
            snprintf(err, errlen, "%s:%d: %s", filename, lineno, msg);
            status = -1;
        } else {
            seen_line[k] = lineno;
        }
    }
    for (int k = 0; k < ndefs && status == 0; k++) {
        if (!seen_line[k]) {
            snprintf(err, errlen, "%s: missing tag '%s' (%s)", filename, defs[k].tag, defs[k].help);
            status = -1;
        }
    }
    free(copy);
    free(seen_line);
    return status;
}

char *params_read_file(const char *filename, char *err, size_t errlen)
{
    FILE *f = fopen(filename, "rb");
    if (!f) {
        snprintf(err, errlen, "cannot open parameter file '%s': %s", filename, strerror(errno));
        return NULL;
    }
    size_t cap = 4096, len = 0, got;
    char *buf = malloc(cap);
    while ((got = fread(buf + len, 1, cap - len - 1, f)) > 0) {
        len += got;
        if (cap - len < 2) buf = realloc(buf, cap *= 2);
    }
    buf[len] = '\0';
    fclose(f);
    if (strlen(buf) != len) {
        snprintf(err, errlen, "parameter file '%s' contains a NUL byte: not a text file", filename);
        free(buf);
        return NULL;
    }
    return buf;
}

void params_print(FILE *out, const struct param_def *defs, int ndefs)
{
    for (int k = 0; k < ndefs; k++) {
        const struct param_def *d = &defs[k];
        fprintf(out, "  %-26s ", d->tag);
        switch (d->type) {
        case PARAM_STRING: fprintf(out, "%s", (const char *)d->dest); break;
        case PARAM_DOUBLE: fprintf(out, "%.10g", *(const double *)d->dest); break;
        case PARAM_INT: fprintf(out, "%d", *(const int *)d->dest); break;
        case PARAM_LIST: {
            const struct param_list *l = d->dest;
            for (int i = 0; i < l->n; i++) fprintf(out, "%s%.10g", i ? "," : "", l->v[i]);
            break;
        }
        }
        fprintf(out, "    %% %s\n", d->help);
    }
}

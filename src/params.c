/* Parser for GIZMO-style parameter files; see params.h. */
#include "params.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Strip leading and trailing white space in place; returns the new start. */
static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

/* Parse a whole string as one finite number: 0 on success, -1 when it is not a number,
 * -2 when it is one but beyond the range of doubles (too large, or nonzero and below the
 * smallest normal double: strtod's ERANGE). */
static int parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    const int range = errno == ERANGE;
    while (isspace((unsigned char)*end)) end++;
    if (end == s || *end != '\0') return -1;
    if (range || !isfinite(v)) return isnan(v) ? -1 : -2;
    *out = v;
    return 0;
}

/* The message for a value parse_number refused with code `code`. */
static void number_error(char *err, size_t errlen, const char *tag, const char *entry, const char *val, int code)
{
    if (code == -2)
        snprintf(err, errlen, "tag '%s': %s'%s' is out of the range of double-precision numbers (magnitudes from "
                 "%.3g to %.3g, or 0)", tag, entry, val, DBL_MIN, DBL_MAX);
    else
        snprintf(err, errlen, "tag '%s': %scannot read '%s' as a number", tag, entry, val);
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
    case PARAM_INT: {
        const int code = parse_number(val, &v);
        if (code) {
            number_error(err, errlen, d->tag, "", val, code);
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
    }
    case PARAM_LIST: {
        struct param_list *l = d->dest;
        l->n = 0;
        /* split at every comma by hand: strtok would skip empty entries ("10,", ",10", "1,,1") */
        for (char *tok = val, *next; tok; tok = next) {
            char *comma = strchr(tok, ',');
            next = comma ? comma + 1 : NULL;
            if (comma) *comma = '\0';
            tok = trim(tok);
            if (*tok == '\0') {
                snprintf(err, errlen, "tag '%s': entry %d is empty (a stray comma?); write the numbers as 1,2,3",
                         d->tag, l->n + 1);
                return -1;
            }
            if (l->n == MAX_PHASES) {
                snprintf(err, errlen, "tag '%s': more than %d entries", d->tag, MAX_PHASES);
                return -1;
            }
            const int code = parse_number(tok, &v);
            if (code) {
                char entry[32];
                snprintf(entry, sizeof entry, "entry %d, ", l->n + 1);
                number_error(err, errlen, d->tag, entry, tok, code);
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
    if ((unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB && (unsigned char)text[2] == 0xBF) {
        snprintf(err, errlen, "%s:1: the file starts with a UTF-8 byte-order mark (bytes EF BB BF), which is not part "
                 "of any tag; save it as plain UTF-8 without BOM", filename);
        return -1;
    }
    for (const char *c = text; *c; c++)
        if (*c == '\r' && c[1] != '\n') {
            int line = 1;
            for (const char *d = text; d < c; d++) line += *d == '\n';
            snprintf(err, errlen, "%s:%d: a carriage return (CR) that does not end a CRLF line: the file has CR-only "
                     "(old Mac) line ends; convert them to LF", filename, line);
            return -1;
        }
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
    struct stat st;
    if (stat(filename, &st) == 0 && S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "parameter file '%s' is a folder, not a file", filename);
        return NULL;
    }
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
    const int bad = ferror(f);
    fclose(f);
    if (bad) {
        snprintf(err, errlen, "cannot read parameter file '%s': %s", filename, strerror(errno));
        free(buf);
        return NULL;
    }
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

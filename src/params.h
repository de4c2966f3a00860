/* GIZMO-style parameter files: "Tag value" lines, "%" starts a comment.
 *
 * A table of param_def says which tags exist, their type, their allowed range and
 * where the value goes. Every tag in the table is required; unknown, duplicated,
 * unparsable or out-of-range tags are errors that name the file, the line and the
 * tag. Tags that only another build knows are reported with the Config.sh flag
 * they need. */
#ifndef MFMSPH_PARAMS_H
#define MFMSPH_PARAMS_H

#include <stddef.h>
#include <stdio.h>
#include "common.h"

#define PARAM_STRLEN 512

enum param_type {
    PARAM_DOUBLE, /* dest is double* */
    PARAM_INT,    /* dest is int* */
    PARAM_STRING, /* dest is char[PARAM_STRLEN] */
    PARAM_LIST,   /* dest is struct param_list*: comma-separated numbers, one per phase */
};

/* A list of numbers, one per phase. */
struct param_list {
    int n;                  /* number of entries */
    double v[MAX_PHASES];   /* the entries */
};

/* One tag the parameter file must contain. */
struct param_def {
    const char *tag;      /* tag name as written in the file */
    enum param_type type; /* what the value is */
    void *dest;           /* where the parsed value goes */
    double min, max;      /* inclusive range of numbers and list entries */
    const char *help;     /* one line: meaning and units */
};

/* A tag that exists only in builds with `flag` set in Config.sh. */
struct param_foreign {
    const char *tag;  /* tag name */
    const char *flag; /* Config.sh flag that enables it */
};

/* Parse `text` (the contents of `filename`) into the destinations of `defs`.
 * Returns 0 on success; otherwise writes a message naming file, line and tag into
 * err and returns -1. */
int params_parse(const char *text, const char *filename, const struct param_def *defs, int ndefs,
                 const struct param_foreign *foreign, int nforeign, char *err, size_t errlen);

/* Read a whole file into a malloc'ed string; NULL (with err set) if it cannot be read. */
char *params_read_file(const char *filename, char *err, size_t errlen);

/* Print every tag with the value in force, as a parameter file would hold it. */
void params_print(FILE *out, const struct param_def *defs, int ndefs);

#endif

/* A minimal reader of the command line's CSV (a header row, unquoted
 * fields), for the C tests. Header-only, C99. */
#ifndef AXISYM_TEST_CSV_H
#define AXISYM_TEST_CSV_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CSV_LINE 4096
#define CSV_FIELDS 16

typedef struct {
    FILE *file;
    char header[CSV_LINE];
    char line[CSV_LINE];
    char *names[CSV_FIELDS];
    char *fields[CSV_FIELDS];
    int n_names, n_fields;
    long row; /* line number of the current row, from 1 */
} csv;

static int csv_split(char *s, char **out) {
    int n = 0;
    char *end = s + strcspn(s, "\r\n");
    *end = '\0';
    out[n++] = s;
    for (; *s; ++s) {
        if (*s == ',' && n < CSV_FIELDS) {
            *s = '\0';
            out[n++] = s + 1;
        }
    }
    return n;
}

/* Opens `path` and reads its header; exits on failure. */
static void csv_open(csv *c, const char *path) {
    c->file = fopen(path, "r");
    if (!c->file || !fgets(c->header, CSV_LINE, c->file)) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    c->n_names = csv_split(c->header, c->names);
    c->row = 1;
}

/* The index of column `name`; exits when there is none. */
static int csv_column(const csv *c, const char *name) {
    int i;
    for (i = 0; i < c->n_names; ++i)
        if (strcmp(c->names[i], name) == 0) return i;
    fprintf(stderr, "no column %s\n", name);
    exit(2);
}

/* Reads the next row; 0 at the end. */
static int csv_next(csv *c) {
    if (!fgets(c->line, CSV_LINE, c->file)) return 0;
    c->n_fields = csv_split(c->line, c->fields);
    c->row += 1;
    return 1;
}

/* Field `i` as a number (strtod, correctly rounded like the command line's
 * parser); NaN when empty. */
static double csv_number(const csv *c, int i) {
    const char *s = i < c->n_fields ? c->fields[i] : "";
    return *s ? strtod(s, NULL) : NAN;
}

static const char *csv_text(const csv *c, int i) {
    return i < c->n_fields ? c->fields[i] : "";
}

static void csv_close(csv *c) {
    if (c->file) fclose(c->file);
    c->file = NULL;
}

#endif

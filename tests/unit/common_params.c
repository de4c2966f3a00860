/* Parameter parser: a good file parses to the right values; each kind of error
 * (unknown, missing, duplicated tag, unparsable value, out of range, bad list,
 * a tag of another build) is refused with a message naming file, line and tag. */
#include <string.h>
#include "check.h"
#include "runparams.h"

static const char *good =
    "% comment line\n"
    "InitCondFile ic.hdf5\nOutputDir out  % trailing comment\nTimeBegin 0\nTimeMax 1.5\n"
    "TimeBetSnapshot 0.1\nCourantFac 0.25\nMaxSizeTimestep 0.01\nMinSizeTimestep 0\nBoxSize 2\n"
    "DesNumNgb 0\nBackgroundPressure 100\nTimeLimitCPU 0\nCpuTimeBetRestartFile 0\nPhaseReferenceDensity 1, 0.001\nPhaseSoundSpeed 30,359\n"
    "PhasePolytropicIndex 7,1\n"
#ifdef VISCOSITY
    "PhaseDynamicViscosity 0.05,0.0005\n"
#endif
    ;

/* Parse text; return the error message ("" on success). */
static const char *parse(const char *text, struct run_params *rp)
{
    static char err[1024];
    struct param_def defs[64];
    const int n = runparams_defs(rp, defs);
    int nf;
    const struct param_foreign *f = runparams_foreign(&nf);
    err[0] = '\0';
    if (params_parse(text, "test.param", defs, n, f, nf, err, sizeof err) == 0)
        runparams_finish(rp, "test.param", err, sizeof err);
    return err;
}

/* Replace the line starting with `tag` in the good file by `line` (NULL: delete it). */
static const char *with_line(const char *tag, const char *line)
{
    static char buf[4096];
    buf[0] = '\0';
    const char *s = good;
    while (*s) {
        const char *e = strchr(s, '\n');
        if (strncmp(s, tag, strlen(tag)) == 0 && s[strlen(tag)] == ' ') {
            if (line) strcat(strcat(buf, line), "\n");
        } else {
            strncat(buf, s, (size_t)(e - s + 1));
        }
        s = e + 1;
    }
    return buf;
}

static void expect(const char *name, const char *text, const char *want1, const char *want2)
{
    struct run_params rp;
    const char *err = parse(text, &rp);
    const int ok = strstr(err, want1) && strstr(err, want2);
    check_true(name, ok);
    if (!ok) printf("     got: '%s'\n", err);
}

int main(void)
{
    struct run_params rp;
    const char *err = parse(good, &rp);
    check_true("good file parses", err[0] == '\0');
    check_small("TimeMax", rp.TimeMax - 1.5, 0.0);
    check_true("two phases", rp.nphases == 2);
    check_small("gas reference density", rp.eos[1].rho0 - 0.001, 0.0);
    check_true("OutputDir without the comment", strcmp(rp.OutputDir, "out") == 0);
    char dup[4096];
    snprintf(dup, sizeof dup, "%sTimeMax 2\n", good);
    expect("unknown tag names file, line, tag", with_line("TimeMax", "TimeMax 1.5\nTimeMaxx 3"), "test.param:6:",
           "unknown tag 'TimeMaxx'");
    expect("missing tag", with_line("CourantFac", NULL), "test.param:", "missing tag 'CourantFac'");
    expect("duplicated tag", dup, "given twice", "'TimeMax'");
    expect("unparsable number", with_line("BoxSize", "BoxSize two"), "test.param:10:", "cannot read 'two'");
    expect("out of range", with_line("CourantFac", "CourantFac 1.5"), "test.param:7:", "'CourantFac'");
    expect("no value", with_line("BoxSize", "BoxSize"), "test.param:10:", "has no value");
    expect("bad list entry", with_line("PhaseSoundSpeed", "PhaseSoundSpeed 30,x"), "'PhaseSoundSpeed'", "entry 2");
    expect("list lengths differ", with_line("PhaseSoundSpeed", "PhaseSoundSpeed 30"), "'PhaseSoundSpeed' has 1",
           "one per phase");
    expect("TimeMax before TimeBegin", with_line("TimeMax", "TimeMax -1"), "TimeMax", "TimeBegin");
    expect("a tag of another build names the flag", with_line("BoxSize", "BoxSize 2\nSurfaceTensionCoeff 1"),
           "SurfaceTensionCoeff", "SURFACE_TENSION");
    /* messages that name the real cause */
    expect("1e-310 is a number out of range", with_line("BoxSize", "BoxSize 1e-310"), "'1e-310' is out of the range",
           "BoxSize");
    expect("1e400 is a number out of range", with_line("TimeMax", "TimeMax 1e400"), "out of the range", "TimeMax");
    expect("list with a trailing comma", with_line("PhaseSoundSpeed", "PhaseSoundSpeed 30,359,"), "'PhaseSoundSpeed'",
           "entry 3 is empty");
    expect("list with a leading comma", with_line("PhaseSoundSpeed", "PhaseSoundSpeed ,30"), "'PhaseSoundSpeed'",
           "entry 1 is empty");
    expect("list with two commas", with_line("PhaseSoundSpeed", "PhaseSoundSpeed 30,,359"), "'PhaseSoundSpeed'",
           "entry 2 is empty");
    expect("list entry out of double range", with_line("PhaseSoundSpeed", "PhaseSoundSpeed 30,1e-320"), "entry 2",
           "out of the range");
    char bom[4096];
    snprintf(bom, sizeof bom, "\xEF\xBB\xBF%s", good);
    expect("a UTF-8 byte-order mark is named", bom, "test.param:1:", "byte-order mark");
    char cr[4096];
    snprintf(cr, sizeof cr, "%s", good);
    for (char *c = cr; *c; c++)
        if (*c == '\n') *c = '\r';
    expect("CR-only line ends are named", cr, "test.param:1:", "CR-only");
    char crlf[8192];
    size_t m = 0;
    for (const char *c = good; *c; c++) {
        if (*c == '\n') crlf[m++] = '\r';
        crlf[m++] = *c;
    }
    crlf[m] = '\0';
    check_true("CRLF line ends still parse", parse(crlf, &rp)[0] == '\0');
    char folder_err[512];
    check_true("a folder as the parameter file is named", params_read_file("/tmp", folder_err, sizeof folder_err) == NULL &&
                                                             strstr(folder_err, "is a folder"));
    expect("an absurd snapshot count names the number", with_line("TimeBetSnapshot", "TimeBetSnapshot 1e-9"),
           "would write 1.5e+09 snapshots", "at most 10000");
#ifndef VISCOSITY
    expect("viscosity without VISCOSITY", with_line("BoxSize", "BoxSize 2\nPhaseDynamicViscosity 1"), "needs a build",
           "VISCOSITY");
#endif
    return check_status();
}

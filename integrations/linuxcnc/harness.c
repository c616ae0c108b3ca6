/* Tests axisymkins.so as LinuxCNC loads it: dlopen the module, set its
 * parameters as rtapi_app does, call rtapi_app_main, then the four
 * kinematics functions along the radial sweep, against the library (the
 * same axisym.h, linked statically here).
 *
 *   harness MODULE.so ROBOT.toml SWEEP.csv
 *
 * The HAL and RTAPI functions the module calls are stubbed below (exported
 * with -rdynamic). Prints "N passed, N failed"; exit 0 when all pass. */
#include "kinematics.h"
#include "axisym.h"

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- stubs of the HAL / RTAPI the module uses ---- */
static int hal_ready_called;
int hal_init(const char *name) { return strcmp(name, "axisymkins") == 0 ? 42 : -1; }
int hal_ready(int id) { hal_ready_called = id == 42; return 0; }
int hal_exit(int id) { (void)id; return 0; }
void *hal_malloc(long size) { static double pool[64]; return size <= (long)sizeof pool ? pool : NULL; }
int hal_pin_s32_new(const char *name, int dir, int **data, int id) {
    static int values[8];
    static int n;
    (void)name, (void)dir, (void)id;
    if (n >= 8) return -1;
    *data = &values[n++];
    return 0;
}
void rtapi_print_msg(int level, const char *fmt, ...) {
    va_list ap;
    (void)level;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
}

/* ---- the checks ---- */
static int passed, failed;
#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (cond) passed++;                                                \
        else {                                                             \
            failed++;                                                      \
            fprintf(stderr, "%s:%d: %s: ", __FILE__, __LINE__, #cond);     \
            fprintf(stderr, __VA_ARGS__);                                  \
            fputc('\n', stderr);                                           \
        }                                                                  \
    } while (0)

typedef int (*fwd_fn)(const double *, EmcPose *, const KINEMATICS_FORWARD_FLAGS *, KINEMATICS_INVERSE_FLAGS *);
typedef int (*inv_fn)(const EmcPose *, double *, const KINEMATICS_INVERSE_FLAGS *, KINEMATICS_FORWARD_FLAGS *);
typedef int (*home_fn)(EmcPose *, double *, KINEMATICS_FORWARD_FLAGS *, KINEMATICS_INVERSE_FLAGS *);
typedef KINEMATICS_TYPE (*type_fn)(void);

static void *sym(void *h, const char *name) {
    void *p = dlsym(h, name);
    if (!p) {
        fprintf(stderr, "axisymkins.so has no %s\n", name);
        exit(2);
    }
    return p;
}

static const double PI = 3.14159265358979323846;
static double deg(double rad) { return rad * (180.0 / PI); }

int main(int argc, char **argv) {
    void *h;
    fwd_fn fwd;
    inv_fn inv;
    home_fn home;
    type_fn type;
    axisym_manipulator *m = NULL;
    static char text[1 << 18];
    char line[256], error[256];
    FILE *f;
    size_t n;
    EmcPose world, prev;
    KINEMATICS_FORWARD_FLAGS ff = 7;
    KINEMATICS_INVERSE_FLAGS fi = 7;
    double joint[9], q[3], phi, hq[3], htcp[3], hphi;
    int rows = 0, j;
    if (argc != 4) {
        fprintf(stderr, "usage: harness MODULE.so ROBOT.toml SWEEP.csv\n");
        return 2;
    }
    h = dlopen(argv[1], RTLD_NOW | RTLD_GLOBAL);
    if (!h) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    fwd = (fwd_fn)sym(h, "kinematicsForward");
    inv = (inv_fn)sym(h, "kinematicsInverse");
    home = (home_fn)sym(h, "kinematicsHome");
    type = (type_fn)sym(h, "kinematicsType");

    /* before rtapi_app_main: no robot, every call fails */
    memset(&world, 0, sizeof world);
    CHECK(inv(&world, joint, &fi, &ff) == -1, "inverse without a robot");
    /* a missing robot parameter, a bad unit, a bad file: rtapi_app_main fails */
    CHECK(((int (*)(void))sym(h, "rtapi_app_main"))() < 0, "no robot= given");
    *(char **)*(void **)sym(h, "rtapi_info_address_robot") = "/no/such/file.toml";
    CHECK(((int (*)(void))sym(h, "rtapi_app_main"))() < 0, "a missing file");
    *(char **)*(void **)sym(h, "rtapi_info_address_robot") = argv[2];
    *(char **)*(void **)sym(h, "rtapi_info_address_units") = "furlong";
    CHECK(((int (*)(void))sym(h, "rtapi_app_main"))() < 0, "bad units");
    *(char **)*(void **)sym(h, "rtapi_info_address_units") = "mm";
    CHECK(((int (*)(void))sym(h, "rtapi_app_main"))() == 0, "load %s", argv[2]);
    CHECK(hal_ready_called, "hal_ready");
    CHECK(type() == KINEMATICS_BOTH, "type %d", (int)type());

    /* the library, on the same robot file */
    f = fopen(argv[2], "rb");
    n = f ? fread(text, 1, sizeof text - 1, f) : 0;
    if (f) fclose(f);
    text[n] = '\0';
    if (axisym_from_toml(text, &m, error, sizeof error) != AXISYM_OK) {
        fprintf(stderr, "%s: %s\n", argv[2], error);
        return 2;
    }

    /* home */
    CHECK(home(&world, joint, &ff, &fi) == 0, "home");
    axisym_home(m, hq, htcp, &hphi);
    for (j = 0; j < 3; ++j) {
        CHECK(joint[j] == deg(hq[j]), "home joint %d: %.17g", j, joint[j]);
        CHECK((&world.tran.x)[j] == htcp[j] * 1000.0, "home world %d", j);
    }
    CHECK(world.c == deg(hphi) && ff == 0 && fi == 0, "home C %.17g", world.c);

    /* the sweep: inverse, then forward seeded from the previous world pose
     * (as motion passes it), starting from an all-zero pose (cold) */
    f = fopen(argv[3], "r");
    if (!f || !fgets(line, sizeof line, f)) return 2;
    memset(&prev, 0, sizeof prev);
    while (fgets(line, sizeof line, f)) {
        double x, y, z;
        EmcPose target, got;
        if (sscanf(line, "%lf,%lf,%lf", &x, &y, &z) != 3) continue;
        rows++;
        memset(&target, 0, sizeof target);
        target.tran.x = x * 1000.0, target.tran.y = y * 1000.0, target.tran.z = z * 1000.0;
        {
            double tcp[3];
            tcp[0] = target.tran.x / 1000.0, tcp[1] = target.tran.y / 1000.0, tcp[2] = target.tran.z / 1000.0;
            CHECK(axisym_ik(m, tcp, NULL, q, &phi) == AXISYM_OK, "library ik at %g", x);
        }
        for (j = 3; j < 9; ++j) joint[j] = -99.0;
        CHECK(inv(&target, joint, &fi, &ff) == 0, "inverse at x = %g", x);
        for (j = 0; j < 3; ++j) CHECK(joint[j] == deg(q[j]), "joint %d at x = %g: %.17g vs %.17g", j, x, joint[j], deg(q[j]));
        CHECK(joint[3] == -99.0, "joint 3 written");
        got = prev;
        CHECK(fwd(joint, &got, &ff, &fi) == 0, "forward at x = %g", x);
        CHECK(fabs(got.tran.x - target.tran.x) < 1e-6 && fabs(got.tran.y) < 1e-6 &&
              fabs(got.tran.z) < 1e-6, "forward at x = %g gives %.17g %.17g %.17g", x,
              got.tran.x, got.tran.y, got.tran.z);
        CHECK(fabs(got.c - deg(phi)) < 1e-9, "yaw at x = %g: %.17g vs %.17g", x, got.c, deg(phi));
        prev = got;
    }
    fclose(f);
    CHECK(rows == 151, "%d rows", rows);

    /* failures: -1, outputs untouched */
    {
        EmcPose far, before;
        double nan_joint[3], keep[3] = {1.0, 2.0, 3.0};
        memset(&far, 0, sizeof far);
        far.tran.x = 5000.0;
        memcpy(joint, keep, sizeof keep);
        CHECK(inv(&far, joint, &fi, &ff) == -1, "inverse out of reach");
        CHECK(memcmp(joint, keep, sizeof keep) == 0, "joints touched on failure");
        nan_joint[0] = NAN, nan_joint[1] = 0.0, nan_joint[2] = 0.0;
        before = prev;
        CHECK(fwd(nan_joint, &prev, &ff, &fi) == -1, "forward of NaN");
        CHECK(memcmp(&before, &prev, sizeof prev) == 0, "world touched on failure");
        CHECK(inv(NULL, joint, &fi, &ff) == -1 && fwd(joint, NULL, &ff, &fi) == -1, "NULL");
    }
    ((void (*)(void))sym(h, "rtapi_app_exit"))();
    CHECK(inv(&prev, joint, &fi, &ff) == -1, "inverse after exit");
    axisym_free(m);
    dlclose(h);
    printf("axisymkins harness: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
